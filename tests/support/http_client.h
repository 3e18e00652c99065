/*
 * http_client.h -- what the HTTP tests share: start the real anisoparamd on
 * an ephemeral port (reading its "listening on http://ADDR:PORT" line),
 * capture its log, stop it with a signal; libcurl request helpers; a raw
 * socket for requests curl will not send (truncated bodies, lying
 * Content-Length).
 */
#ifndef HTTP_CLIENT_H
#define HTTP_CLIENT_H

#include <pthread.h>
#include <stdbool.h>
#include <stddef.h>
#include <sys/types.h>

struct http_daemon {
    pid_t pid;
    bool reaped;     /* http_daemon_alive saw it exit; wait_status holds how */
    int wait_status; /* from waitpid */
    int port;
    char base[64]; /* "http://127.0.0.1:PORT" */
    int err_fd;    /* the daemon's stderr, read by a thread */
    pthread_t reader;
    pthread_mutex_t mu;
    char *log; /* everything it wrote on stderr so far */
    size_t log_len, log_cap;
};

/* Starts $BUILD/anisoparamd --bind 127.0.0.1 --port 0 plus args
 * (NULL-terminated, may be NULL). False if it did not report a port in 10 s. */
bool http_daemon_start(struct http_daemon *d, const char *const *args);
/* Sends sig (0: SIGTERM), waits up to timeout seconds, then SIGKILL.
 * Returns the exit status, 128+signal if killed by one, -1 on timeout. */
int http_daemon_stop(struct http_daemon *d, int sig, double timeout);
/* True while the process is running. */
bool http_daemon_alive(struct http_daemon *d);
/* A copy of the captured stderr (caller frees). */
char *http_daemon_log(struct http_daemon *d);

struct http_resp {
    long status;   /* 0 if no response */
    int curl_code; /* CURLcode */
    char *body;    /* NUL-terminated, caller frees via http_resp_free */
    size_t len;
    char content_type[128];
    char retry_after[32];
    char allow[64];
    double seconds;       /* total time */
    long long uploaded;   /* request body bytes curl sent */
    long long downloaded; /* answer body bytes received (compressed, if it was) */
    char content_encoding[32];
    char vary[64];
};

struct http_part {
    const char *name;
    const char *data;
    size_t len;
    const char *filename; /* non-NULL: sent as a file (as curl -F name=@file) */
};

struct http_req {
    const char *method;       /* NULL: GET, or POST with a body */
    const char *path;         /* with query string */
    const char *content_type; /* NULL: none sent */
    const char *body;
    size_t len;
    const char *accept;
    const struct http_part *parts; /* multipart/form-data when nparts > 0 */
    int nparts;
    bool chunked;                 /* Transfer-Encoding: chunked instead of Content-Length */
    const char *content_encoding; /* sent as Content-Encoding, or NULL */
    bool accept_gzip;             /* Accept-Encoding: gzip; curl decodes the answer */
    long timeout_ms;              /* 0: 60 s */
};

void http_resp_free(struct http_resp *r);
/* Performs req against d; false if curl failed (r->curl_code says why).
 * With $AP_HTTP_RECORD set to a directory, the answer is also written there
 * (tests/scripts/openapi.sh checks those against the OpenAPI document). */
bool http_do(const struct http_daemon *d, const struct http_req *req, struct http_resp *r);
/* GET path; returns the status (0 on failure). r may be NULL. */
long http_get(const struct http_daemon *d, const char *path, struct http_resp *r);

/* Raw TCP: sends n bytes of req; if close_after, shuts the socket right
 * after. Reads the answer up to cap-1 bytes or timeout; returns the bytes
 * read (out is NUL-terminated), -1 on connect failure. */
long http_raw(int port, const char *req, size_t n, char *out, size_t cap, double timeout);
/* The pieces of http_raw, for requests sent in several steps: a connection
 * to 127.0.0.1:port (-1 on failure); send all n bytes; read an answer as
 * http_raw does. The caller closes fd. */
int http_raw_connect(int port);
bool http_raw_send(int fd, const char *p, size_t n);
long http_raw_read(int fd, char *out, size_t cap, double timeout);
/* Opens a connection, sends n bytes, and closes it at once (no read). */
bool http_raw_send_close(int port, const char *req, size_t n);

/* The status code of a raw "HTTP/1.1 NNN ..." answer, 0 if none. */
int http_raw_status(const char *answer);

/* Reads a whole file; NULL on failure. */
char *http_read_file(const char *path, size_t *len);

/* The problem document's "code" (static buffer per call site not needed:
 * writes into out), false if the body is not a problem document. */
bool http_problem_code(const struct http_resp *r, char *out, size_t n);

double http_now(void);
void http_sleep_ms(int ms);

#endif
