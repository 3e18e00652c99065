/*
 * multipart.c -- see multipart.h. The post processor calls iterate() with
 * consecutive pieces of each part (off = offset within the part); a piece
 * that does not continue the current part starts a new one. Each part's bytes are appended to one growing
 * buffer, kept NUL-terminated for the text parsers.
 */
#include "server/multipart.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The post processor's own buffer; field names and boundaries must fit. */
#define PP_BUFFER 65536
/* A request has a handful of parts (mesh, directions, params, six fields);
 * far more is an attack on memory (each part costs an allocation). */
#define MAX_PARTS 256

static bool grow(struct api_part *p, size_t more)
{
    if (p->len + more + 1 <= p->cap)
        return true;
    size_t cap = p->cap ? p->cap : 4096;
    while (cap < p->len + more + 1)
        cap *= 2;
    char *d = realloc(p->data, cap);
    if (!d)
        return false;
    p->data = d;
    p->cap = cap;
    return true;
}

static enum MHD_Result iterate(void *cls, enum MHD_ValueKind kind, const char *key,
                               const char *filename, const char *content_type,
                               const char *transfer_encoding, const char *data, uint64_t off,
                               size_t size)
{
    struct srv_multipart *mp = cls;
    (void)kind;
    (void)filename;
    (void)content_type;
    (void)transfer_encoding;
    if (!key) {
        snprintf(mp->error, sizeof mp->error, "a part has no name");
        mp->failed = true;
        return MHD_NO;
    }
    /* A piece continues the current part when it names it and starts where
     * it ends. (libmicrohttpd may announce a part with an empty piece at
     * off 0 and then deliver its first bytes at off 0 again, when the body
     * is split right after a short value.) */
    bool continues =
        mp->current && strcmp(mp->current->name, key) == 0 && off == (uint64_t)mp->current->len;
    if (!continues) {
        if (++mp->nparts > MAX_PARTS) {
            snprintf(mp->error, sizeof mp->error, "more than %d parts", MAX_PARTS);
            mp->failed = true;
            return MHD_NO;
        }
        /* current is the last part: appending after it walks nothing. */
        struct api_part **tail = mp->current ? &mp->current->next : &mp->parts;
        if (!api_parts_add(tail, key, "", 0))
            goto no_memory;
        mp->current = *tail;
    }
    if (size) {
        struct api_part *p = mp->current;
        if (!grow(p, size))
            goto no_memory;
        memcpy(p->data + p->len, data, size);
        p->len += size;
        p->data[p->len] = '\0';
    }
    return MHD_YES;
no_memory:
    snprintf(mp->error, sizeof mp->error, "out of memory decoding part '%s'", key);
    mp->failed = true;
    mp->nomem = true;
    return MHD_NO;
}

bool srv_multipart_begin(struct srv_multipart *mp, struct MHD_Connection *conn)
{
    memset(mp, 0, sizeof *mp);
    mp->pp = MHD_create_post_processor(conn, PP_BUFFER, iterate, mp);
    if (!mp->pp) {
        snprintf(mp->error, sizeof mp->error,
                 "multipart/form-data needs a boundary parameter of 2 or more characters "
                 "in Content-Type");
        mp->failed = true;
        return false;
    }
    return true;
}

bool srv_multipart_feed(struct srv_multipart *mp, const char *data, size_t size)
{
    if (mp->failed || !mp->pp)
        return false;
    if (MHD_post_process(mp->pp, data, size) != MHD_YES) {
        if (!mp->error[0])
            snprintf(mp->error, sizeof mp->error, "malformed multipart/form-data body");
        mp->failed = true;
        return false;
    }
    return true;
}

bool srv_multipart_end(struct srv_multipart *mp)
{
    if (mp->pp) {
        if (MHD_destroy_post_processor(mp->pp) != MHD_YES && !mp->failed) {
            snprintf(mp->error, sizeof mp->error,
                     "multipart/form-data body ends before its closing boundary");
            mp->failed = true;
        }
        mp->pp = NULL;
    }
    if (!mp->failed && !mp->parts) {
        snprintf(mp->error, sizeof mp->error, "multipart/form-data body has no parts");
        mp->failed = true;
    }
    return !mp->failed;
}

struct api_part *srv_multipart_take(struct srv_multipart *mp)
{
    struct api_part *p = mp->parts;
    mp->parts = mp->current = NULL;
    return p;
}

void srv_multipart_free(struct srv_multipart *mp)
{
    if (mp->pp)
        MHD_destroy_post_processor(mp->pp);
    mp->pp = NULL;
    api_parts_free(mp->parts);
    mp->parts = mp->current = NULL;
}
