/*
 * http_request.h -- the state of one HTTP request and the functions the
 * http_*.c files share. Internal to server/.
 *
 * A request's state lives behind libmicrohttpd's per-request pointer and is
 * freed in one place, request_completed() in http.c. The access handler is
 * called (1) once the headers are in: framing (http_framing.c), route,
 * method, negotiation and size checks, each refusing at once (a response queued here makes libmicrohttpd
 * skip the body and close, so 413 goes out before the upload); (2) for each
 * piece of the body: appended to one buffer, or decoded by the multipart
 * post processor; (3) at the end of the body: the job is queued and the
 * connection suspended; (4) after a worker (or the watcher) resumed it: the
 * response is queued. HTTP threads never parse a mesh or solve.
 */
#ifndef SRV_HTTP_REQUEST_H
#define SRV_HTTP_REQUEST_H

#include <microhttpd.h>

#include "api/error.h"
#include "api/gzip.h"
#include "api/part.h"
#include "api/pipeline.h"
#include "server/http.h"
#include "server/multipart.h"

/* PH_GET: a GET route answers on the second call, when the (empty) request
 * is complete; answering in the first call makes libmicrohttpd close the
 * connection, which would cost keep-alive clients a reconnect per request. */
enum phase { PH_HEADERS = 0, PH_GET, PH_BODY, PH_SUSPENDED, PH_DONE };

struct request {
    struct srv_server *srv;
    int route; /* srv_route_id or SRV_ROUTE_OTHER */
    enum phase phase;
    double t0;
    char method[16];
    char path[256];
    /* the body */
    enum api_body_kind kind;
    char *body;
    size_t len, cap, received;
    size_t announced; /* Content-Length; 0 when chunked */
    size_t charged;   /* bytes of the memory budget the body holds */
    bool body_failed; /* body_err says why; answered at the end of the body */
    struct api_error body_err;
    struct api_gunzip *gz; /* Content-Encoding gzip or deflate: the decoder */
    struct api_buf plain;  /* what gz decoded (multipart: the last piece) */
    bool is_multipart;
    struct srv_multipart mp;
    struct api_part *query;
    int format; /* the output row (api/output.h) */
    struct srv_job *job;
    bool counted_solve; /* counted in srv_server.solves_in_flight */
    bool gzipped;       /* the answer's body is gzip-compressed already */
    bool accepts_gzip;  /* Accept-Encoding allows gzip (read at the headers) */
    /* for the log line and metrics */
    int status;
    size_t bytes;
    long vertices;
};

/* http_reply.c: answers. Each queues a response (or closes on no memory)
 * and marks the request done. */
enum MHD_Result srv_send_buffer(struct request *rq, struct MHD_Connection *conn, int status,
                                const char *ctype, struct api_buf *body, const char *allow,
                                int retry_after, bool close);
enum MHD_Result srv_send_static(struct request *rq, struct MHD_Connection *conn, int status,
                                const char *ctype, const char *data, size_t len);
/* Queues resp, which the caller made and added its own headers to (NULL:
 * out of memory, close); bytes: the body's size, for the log line. */
enum MHD_Result srv_send_response(struct request *rq, struct MHD_Connection *conn, int status,
                                  struct MHD_Response *resp, const char *ctype, size_t bytes);
enum MHD_Result srv_send_error(struct request *rq, struct MHD_Connection *conn,
                               const struct api_error *err, const char *allow);
enum MHD_Result srv_send_problem(struct request *rq, struct MHD_Connection *conn,
                                 enum api_code code, const char *allow, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;
int srv_retry_after_seconds(struct srv_server *s);

/* http_framing.c: the request line and headers, before routing (framing
 * that could smuggle a request, URL escapes, size limits). True when the
 * request may go on; otherwise a problem document is queued with
 * Connection: close and *ret is what the access handler returns. */
bool srv_framing_check(struct request *rq, struct MHD_Connection *conn, const char *version,
                       enum MHD_Result *ret);

/* http_get.c: the GET routes. */
enum MHD_Result srv_get_route(struct request *rq, struct MHD_Connection *conn);

/* http_post.c: POST /v1/parameterize. */
enum MHD_Result srv_post_begin(struct request *rq, struct MHD_Connection *conn);
void srv_post_body_piece(struct request *rq, const char *data, size_t size);
/* Frees the body and gives its memory back (request_completed). */
void srv_post_free(struct request *rq);
enum MHD_Result srv_post_end(struct request *rq, struct MHD_Connection *conn);
enum MHD_Result srv_post_answer(struct request *rq, struct MHD_Connection *conn);

#endif
