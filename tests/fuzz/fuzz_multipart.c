/*
 * fuzz_multipart.c -- libFuzzer entry point for multipart/form-data bodies:
 * server/multipart.c over libmicrohttpd's own post processor, then the
 * parts into a request (api_request_from_body + api_request_finish), as the
 * daemon's POST /v1/parameterize does. The post processor needs a real
 * connection, so each input is sent over a socketpair to an in-process
 * daemon (no listen socket, polled from this thread).
 *
 * Input: the first line is what follows "multipart/form-data" in the
 * Content-Type header (say "; boundary=XyZ"), the rest is the body, sent
 * with its Content-Length. Checked: a body refused has an error message, and
 * every request gets an answer (not a closed connection). Built and run by `make fuzz`
 * (tests/fuzz/run.sh: seeds, time limits).
 */
#include "api/pipeline.h"
#include "server/multipart.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

struct state {
    struct srv_multipart mp;
    bool begun; /* srv_multipart_begin succeeded */
};

/* The parts as the daemon's worker reads them. */
static void parse_parts(struct api_part *parts)
{
    struct api_request r;
    struct api_error err;
    struct api_limits lim = {100000, 1024, 1024};
    char *body = NULL;
    memset(&err, 0, sizeof err);
    api_request_init(&r);
    if (api_request_from_body(&r, API_BODY_MULTIPART, &body, 0, parts, NULL, &err))
        api_request_finish(&r, &lim, &err);
    api_request_free(&r);
    api_parts_free(parts);
}

static enum MHD_Result reply(struct MHD_Connection *conn, unsigned status)
{
    struct MHD_Response *resp = MHD_create_response_from_buffer(0, "", MHD_RESPMEM_PERSISTENT);
    enum MHD_Result ret = MHD_queue_response(conn, status, resp);
    MHD_destroy_response(resp);
    return ret;
}

static enum MHD_Result handler(void *cls, struct MHD_Connection *conn, const char *url,
                               const char *method, const char *version, const char *upload,
                               size_t *upload_size, void **con_cls)
{
    struct state *st = *con_cls;
    (void)cls;
    (void)url;
    (void)method;
    (void)version;
    if (!st) {
        st = calloc(1, sizeof *st);
        if (!st)
            return MHD_NO;
        *con_cls = st;
        st->begun = srv_multipart_begin(&st->mp, conn);
        if (!st->begun && !st->mp.error[0])
            __builtin_trap(); /* a refusal names its reason */
        return MHD_YES;
    }
    if (*upload_size) {
        if (st->begun && !srv_multipart_feed(&st->mp, upload, *upload_size) && !st->mp.error[0])
            __builtin_trap();
        *upload_size = 0;
        return MHD_YES;
    }
    if (!st->begun)
        return reply(conn, 400);
    if (!srv_multipart_end(&st->mp)) {
        if (!st->mp.error[0])
            __builtin_trap();
        return reply(conn, 400);
    }
    parse_parts(srv_multipart_take(&st->mp));
    return reply(conn, 200);
}

static void completed(void *cls, struct MHD_Connection *conn, void **con_cls,
                      enum MHD_RequestTerminationCode toe)
{
    struct state *st = *con_cls;
    (void)cls;
    (void)conn;
    (void)toe;
    if (st) {
        srv_multipart_free(&st->mp);
        free(st);
    }
    *con_cls = NULL;
}

static struct MHD_Daemon *daemon_once(void)
{
    static struct MHD_Daemon *d;
    if (!d)
        d = MHD_start_daemon(MHD_USE_NO_LISTEN_SOCKET, 0, NULL, NULL, handler, NULL,
                             MHD_OPTION_NOTIFY_COMPLETED, completed, NULL,
                             MHD_OPTION_CONNECTION_TIMEOUT, 5u, MHD_OPTION_END);
    return d;
}

/* The request: headers with the fuzzed Content-Type parameters, then the body. */
static char *make_request(const uint8_t *data, size_t size, size_t *len)
{
    const uint8_t *nl = memchr(data, '\n', size);
    size_t plen = nl ? (size_t)(nl - data) : 0, blen = nl ? size - plen - 1 : size;
    const uint8_t *body = nl ? nl + 1 : data;
    char params[256];
    size_t k = 0;
    for (size_t i = 0; i < plen && k + 1 < sizeof params; i++)
        if (data[i] != '\r' && data[i] != '\0')
            params[k++] = (char)data[i]; /* one header line: no CR, LF or NUL in it */
    params[k] = '\0';
    char head[512];
    int n = snprintf(head, sizeof head,
                     "POST /v1/parameterize HTTP/1.1\r\nHost: fuzz\r\n"
                     "Content-Type: multipart/form-data%s\r\nContent-Length: %zu\r\n"
                     "Connection: close\r\n\r\n",
                     params, blen);
    char *req = malloc((size_t)n + blen + 1);
    if (!req)
        return NULL;
    memcpy(req, head, (size_t)n);
    if (blen)
        memcpy(req + n, body, blen);
    *len = (size_t)n + blen;
    return req;
}

/* Sends req on fd while the daemon runs, reads the answer to its end. */
static size_t exchange(struct MHD_Daemon *d, int fd, const char *req, size_t len)
{
    size_t sent = 0, got = 0;
    char buf[4096];
    for (int rounds = 0; rounds < 100000; rounds++) {
        if (sent < len) {
            ssize_t w = write(fd, req + sent, len - sent);
            if (w > 0)
                sent += (size_t)w;
        }
        MHD_run(d);
        ssize_t r = read(fd, buf, sizeof buf);
        if (r > 0)
            got += (size_t)r;
        else if (r == 0)
            break; /* the daemon closed: the answer is complete */
        else if (errno != EAGAIN && errno != EWOULDBLOCK)
            break;
    }
    return got;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct MHD_Daemon *d = daemon_once();
    int sv[2];
    size_t len;
    if (!d || socketpair(AF_UNIX, SOCK_STREAM, 0, sv) != 0)
        return 0;
    char *req = make_request(data, size, &len);
    struct sockaddr_in peer;
    memset(&peer, 0, sizeof peer);
    peer.sin_family = AF_INET;
    peer.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    fcntl(sv[0], F_SETFL, O_NONBLOCK);
    if (!req ||
        MHD_add_connection(d, sv[1], (const struct sockaddr *)&peer, sizeof peer) != MHD_YES) {
        free(req);
        close(sv[0]);
        close(sv[1]);
        return 0;
    }
    size_t got = exchange(d, sv[0], req, len);
    if (got == 0)
        __builtin_trap(); /* every request is answered, none just dropped */
    close(sv[0]);
    MHD_run(d); /* the daemon notices the close and frees the connection */
    free(req);
    return 0;
}
