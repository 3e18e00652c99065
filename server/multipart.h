/*
 * multipart.h -- multipart/form-data bodies as curl -F sends them, decoded
 * incrementally by libmicrohttpd's post processor while the body arrives, so
 * only the decoded parts are held (never the raw body as well).
 */
#ifndef SRV_MULTIPART_H
#define SRV_MULTIPART_H

#include <stdbool.h>
#include <stddef.h>

#include <microhttpd.h>

#include "api/part.h"

struct srv_multipart {
    struct MHD_PostProcessor *pp;
    struct api_part *parts;   /* decoded so far, in arrival order */
    struct api_part *current; /* the part being filled, the last one */
    int nparts;
    bool failed;
    bool nomem;      /* failed for want of memory (503, not 400) */
    char error[200]; /* what went wrong, when failed */
};

/* False (with mp->error) when the Content-Type has no usable boundary. */
bool srv_multipart_begin(struct srv_multipart *mp, struct MHD_Connection *conn);
/* Feeds the next bytes of the body; false once the body is malformed. */
bool srv_multipart_feed(struct srv_multipart *mp, const char *data, size_t size);
/* Ends the body; false when it was truncated or malformed. The parts stay
 * in mp->parts (take them with srv_multipart_take). */
bool srv_multipart_end(struct srv_multipart *mp);
struct api_part *srv_multipart_take(struct srv_multipart *mp);
void srv_multipart_free(struct srv_multipart *mp); /* idempotent */

#endif
