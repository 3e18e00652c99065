/*
 * static_files.c -- see static_files.h. Each file of SRV_STATIC_ASSETS is
 * embedded with .incbin (as openapi.c embeds its template), so the bytes
 * served are the bytes of the build and nothing is read at run time. The
 * ETags are 64-bit FNV-1a hashes of those bytes, computed once on first
 * use. The HTML page carries a Content-Security-Policy that admits nothing
 * but this daemon, so the viewer cannot load from elsewhere by mistake.
 */
#include "server/static_files.h"

#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "server/http_request.h"

#define SRV_ASSET_BYTES_(sym, path, file, ctype, cache)                                            \
    ".balign 16\n"                                                                                 \
    ".globl srv_asset_" #sym "_start_\n"                                                           \
    ".hidden srv_asset_" #sym "_start_\n"                                                          \
    ".globl srv_asset_" #sym "_end_\n"                                                             \
    ".hidden srv_asset_" #sym "_end_\n"                                                            \
    "srv_asset_" #sym "_start_:\n"                                                                 \
    ".incbin \"" file "\"\n"                                                                       \
    "srv_asset_" #sym "_end_:\n"                                                                   \
    ".byte 0\n"
__asm__(".pushsection .rodata\n" SRV_STATIC_ASSETS(SRV_ASSET_BYTES_) ".popsection\n");
#undef SRV_ASSET_BYTES_

#define SRV_ASSET_SYMBOLS_(sym, path, file, ctype, cache)                                          \
    extern const char srv_asset_##sym##_start_[], srv_asset_##sym##_end_[];
SRV_STATIC_ASSETS(SRV_ASSET_SYMBOLS_)
#undef SRV_ASSET_SYMBOLS_

enum {
#define SRV_ASSET_ID_(sym, path, file, ctype, cache) ASSET_##sym,
    SRV_STATIC_ASSETS(SRV_ASSET_ID_)
#undef SRV_ASSET_ID_
        ASSET_COUNT
};

static struct srv_asset assets[ASSET_COUNT];
static char etags[ASSET_COUNT][24];
static pthread_once_t assets_once = PTHREAD_ONCE_INIT;

static uint64_t fnv1a(const char *p, size_t n)
{
    uint64_t h = 14695981039346656037ull;
    for (size_t i = 0; i < n; i++)
        h = (h ^ (unsigned char)p[i]) * 1099511628211ull;
    return h;
}

static void assets_init(void)
{
    int i = 0;
#define SRV_ASSET_ROW_(sym, path_, file, ctype_, cache)                                            \
    assets[i] = (struct srv_asset){                                                                \
        .path = path_,                                                                             \
        .data = srv_asset_##sym##_start_,                                                          \
        .len = (size_t)(srv_asset_##sym##_end_ - srv_asset_##sym##_start_),                        \
        .ctype = ctype_,                                                                           \
        .cache_control = cache,                                                                    \
        .etag = etags[i],                                                                          \
    };                                                                                             \
    i++;
    SRV_STATIC_ASSETS(SRV_ASSET_ROW_)
#undef SRV_ASSET_ROW_
    for (i = 0; i < ASSET_COUNT; i++)
        snprintf(etags[i], sizeof etags[i], "\"%016llx\"",
                 (unsigned long long)fnv1a(assets[i].data, assets[i].len));
}

const struct srv_asset *srv_static_find(const char *path)
{
    pthread_once(&assets_once, assets_init);
    for (int i = 0; i < ASSET_COUNT; i++)
        if (!strcmp(path, assets[i].path))
            return &assets[i];
    return NULL;
}

/* Whether the If-None-Match list names etag, by the weak comparison RFC
 * 9110 §13.1.2 prescribes (a W/ prefix is ignored), or is "*". */
static bool etag_listed(const char *list, const char *etag)
{
    size_t n = strlen(etag);
    for (const char *p = list; *p;) {
        p += strspn(p, " \t,");
        if (*p == '*')
            return true;
        if (!strncmp(p, "W/", 2))
            p += 2;
        if (!strncmp(p, etag, n) && (p[n] == '\0' || strchr(" \t,", p[n])))
            return true;
        p += strcspn(p, ",");
    }
    return false;
}

static void add_headers(struct MHD_Response *resp, const struct srv_asset *a)
{
    MHD_add_response_header(resp, MHD_HTTP_HEADER_CACHE_CONTROL, a->cache_control);
    MHD_add_response_header(resp, MHD_HTTP_HEADER_ETAG, a->etag);
    MHD_add_response_header(resp, "X-Content-Type-Options", "nosniff");
    if (!strncmp(a->ctype, "text/html", 9)) {
        MHD_add_response_header(resp, "Content-Security-Policy",
                                "default-src 'self'; img-src 'self' data: blob:; "
                                "object-src 'none'; base-uri 'none'; frame-ancestors 'none'");
        MHD_add_response_header(resp, "Referrer-Policy", "no-referrer");
    }
}

enum MHD_Result srv_static_answer(struct request *rq, struct MHD_Connection *conn)
{
    const struct srv_asset *a = srv_static_find(rq->path);
    if (!a)
        return srv_send_problem(rq, conn, API_CODE_NOT_FOUND, NULL, "no file %s", rq->path);
    const char *inm =
        MHD_lookup_connection_value(conn, MHD_HEADER_KIND, MHD_HTTP_HEADER_IF_NONE_MATCH);
    bool fresh = inm && etag_listed(inm, a->etag);
    size_t len = fresh ? 0 : a->len;
    struct MHD_Response *resp =
        MHD_create_response_from_buffer(len, (void *)a->data, MHD_RESPMEM_PERSISTENT);
    if (resp)
        add_headers(resp, a);
    return srv_send_response(rq, conn, fresh ? MHD_HTTP_NOT_MODIFIED : MHD_HTTP_OK, resp,
                             fresh ? NULL : a->ctype, len);
}
