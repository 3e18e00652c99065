/*
 * http_client.c -- see http_client.h.
 */
#include "tests/support/http_client.h"

#include <arpa/inet.h>
#include <ctype.h>
#include <cjson/cJSON.h>
#include <curl/curl.h>
#include <errno.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "tests/support/testlib.h"

double http_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void http_sleep_ms(int ms)
{
    struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

static pthread_once_t curl_once = PTHREAD_ONCE_INIT;
static void curl_init_once(void)
{
    curl_global_init(CURL_GLOBAL_DEFAULT);
}

/* ---------------------------------------------------------------- daemon */

static void log_append(struct http_daemon *d, const char *s, size_t n)
{
    pthread_mutex_lock(&d->mu);
    if (d->log_len + n + 1 > d->log_cap) {
        size_t cap = d->log_cap ? d->log_cap : 65536;
        while (cap < d->log_len + n + 1)
            cap *= 2;
        char *p = realloc(d->log, cap);
        if (!p) {
            pthread_mutex_unlock(&d->mu);
            return;
        }
        d->log = p;
        d->log_cap = cap;
    }
    memcpy(d->log + d->log_len, s, n);
    d->log_len += n;
    d->log[d->log_len] = '\0';
    pthread_mutex_unlock(&d->mu);
}

static void *reader_main(void *arg)
{
    struct http_daemon *d = arg;
    char buf[8192];
    ssize_t n;
    while ((n = read(d->err_fd, buf, sizeof buf)) > 0 || (n < 0 && errno == EINTR))
        if (n > 0)
            log_append(d, buf, (size_t)n);
    return NULL;
}

bool http_daemon_start(struct http_daemon *d, const char *const *args)
{
    pthread_once(&curl_once, curl_init_once);
    memset(d, 0, sizeof *d);
    pthread_mutex_init(&d->mu, NULL);
    char exe[512];
    snprintf(exe, sizeof exe, "%s/anisoparamd", test_build_dir());
    const char *argv[64];
    int argc = 0;
    argv[argc++] = exe;
    argv[argc++] = "--bind";
    argv[argc++] = "127.0.0.1";
    argv[argc++] = "--port";
    argv[argc++] = "0";
    for (int i = 0; args && args[i] && argc < 62; i++)
        argv[argc++] = args[i];
    argv[argc] = NULL;
    int pfd[2];
    if (pipe(pfd) != 0)
        return false;
    pid_t pid = fork();
    if (pid < 0)
        return false;
    if (pid == 0) {
        dup2(pfd[1], 2);
        close(pfd[0]);
        close(pfd[1]);
        execv(exe, (char *const *)argv);
        fprintf(stderr, "cannot exec %s: %s\n", exe, strerror(errno));
        _exit(127);
    }
    close(pfd[1]);
    d->pid = pid;
    d->err_fd = pfd[0];
    if (pthread_create(&d->reader, NULL, reader_main, d) != 0)
        return false;
    double until = http_now() + 10;
    while (http_now() < until) {
        pthread_mutex_lock(&d->mu);
        const char *l = d->log ? strstr(d->log, "listening on http://") : NULL;
        const char *colon = l ? strchr(l + strlen("listening on http://"), ':') : NULL;
        bool have = colon && strchr(colon, '\n');
        if (have)
            d->port = atoi(colon + 1);
        pthread_mutex_unlock(&d->mu);
        if (have && d->port > 0) {
            snprintf(d->base, sizeof d->base, "http://127.0.0.1:%d", d->port);
            return true;
        }
        if (!http_daemon_alive(d))
            break;
        http_sleep_ms(10);
    }
    fprintf(stderr, "# daemon did not start; its stderr:\n%s\n", d->log ? d->log : "");
    http_daemon_stop(d, SIGKILL, 2);
    return false;
}

bool http_daemon_alive(struct http_daemon *d)
{
    if (d->pid <= 0 || d->reaped)
        return false;
    if (waitpid(d->pid, &d->wait_status, WNOHANG) != d->pid)
        return true;
    d->reaped = true; /* keep the status for http_daemon_stop */
    return false;
}

int http_daemon_stop(struct http_daemon *d, int sig, double timeout)
{
    int status = d->wait_status, rc = -1;
    if (d->pid <= 0)
        return -1;
    if (!d->reaped)
        kill(d->pid, sig ? sig : SIGTERM);
    double until = http_now() + timeout;
    for (;;) {
        if (d->reaped || waitpid(d->pid, &status, WNOHANG) == d->pid) {
            rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
            break;
        }
        if (http_now() > until) {
            kill(d->pid, SIGKILL);
            waitpid(d->pid, &status, 0);
            rc = -1;
            break;
        }
        http_sleep_ms(10);
    }
    d->pid = 0;
    pthread_join(d->reader, NULL);
    close(d->err_fd);
    if (rc != 0)
        fprintf(stderr, "# daemon exit status %d; its stderr ends:\n%s\n", rc,
                d->log_len > 3000 ? d->log + d->log_len - 3000
                : d->log          ? d->log
                                  : "");
    free(d->log);
    d->log = NULL;
    d->log_len = d->log_cap = 0;
    pthread_mutex_destroy(&d->mu);
    return rc;
}

char *http_daemon_log(struct http_daemon *d)
{
    pthread_mutex_lock(&d->mu);
    char *c = strdup(d->log ? d->log : "");
    pthread_mutex_unlock(&d->mu);
    return c;
}

/* ---------------------------------------------------------------- curl */

struct sink {
    char *data;
    size_t len, cap;
};

static size_t on_body(char *p, size_t sz, size_t n, void *arg)
{
    struct sink *s = arg;
    size_t k = sz * n;
    if (s->len + k + 1 > s->cap) {
        size_t cap = s->cap ? s->cap * 2 : 65536;
        while (cap < s->len + k + 1)
            cap *= 2;
        char *q = realloc(s->data, cap);
        if (!q)
            return 0;
        s->data = q;
        s->cap = cap;
    }
    memcpy(s->data + s->len, p, k);
    s->len += k;
    s->data[s->len] = '\0';
    return k;
}

static void header_value(const char *line, size_t n, const char *name, char *out, size_t cap)
{
    size_t k = strlen(name);
    if (n <= k + 1 || strncasecmp(line, name, k) != 0 || line[k] != ':')
        return;
    const char *v = line + k + 1;
    const char *end = line + n;
    while (v < end && (*v == ' ' || *v == '\t'))
        v++;
    while (end > v && (end[-1] == '\r' || end[-1] == '\n' || end[-1] == ' '))
        end--;
    size_t m = (size_t)(end - v);
    if (m >= cap)
        m = cap - 1;
    memcpy(out, v, m);
    out[m] = '\0';
}

static size_t on_header(char *p, size_t sz, size_t n, void *arg)
{
    struct http_resp *r = arg;
    size_t k = sz * n;
    header_value(p, k, "Retry-After", r->retry_after, sizeof r->retry_after);
    header_value(p, k, "Allow", r->allow, sizeof r->allow);
    header_value(p, k, "Content-Encoding", r->content_encoding, sizeof r->content_encoding);
    header_value(p, k, "Vary", r->vary, sizeof r->vary);
    return k;
}

/* Streams a body for the chunked case (no Content-Length known to curl). */
struct source {
    const char *data;
    size_t len, off;
};

static size_t on_read(char *buf, size_t sz, size_t n, void *arg)
{
    struct source *s = arg;
    size_t k = sz * n;
    if (k > s->len - s->off)
        k = s->len - s->off;
    if (k > 65536)
        k = 65536;
    memcpy(buf, s->data + s->off, k);
    s->off += k;
    return k;
}

void http_resp_free(struct http_resp *r)
{
    free(r->body);
    memset(r, 0, sizeof *r);
}

/* With $AP_HTTP_RECORD naming a directory, every answer http_do() gets is
 * written there as one JSON file: method, path, status, every header (names
 * lower-cased) and the body (up to RECORD_MAX bytes of text), so that
 * tests/scripts/openapi.sh checks what every HTTP test received against the
 * OpenAPI document. Best effort: a file that cannot be written is skipped. */
#define RECORD_MAX ((size_t)4 << 20)

static void record_headers(CURL *c, cJSON *h)
{
    struct curl_header *prev = NULL, *e;
    while ((e = curl_easy_nextheader(c, CURLH_HEADER, -1, prev)) != NULL) {
        char name[128];
        size_t k = 0;
        for (; e->name[k] && k + 1 < sizeof name; k++)
            name[k] = (char)tolower((unsigned char)e->name[k]);
        name[k] = '\0';
        if (!cJSON_GetObjectItemCaseSensitive(h, name))
            cJSON_AddStringToObject(h, name, e->value);
        prev = e;
    }
}

static void record_answer(CURL *c, const struct http_req *q, const struct http_resp *r)
{
    static atomic_int seq;
    const char *dir = getenv("AP_HTTP_RECORD");
    if (!dir || !*dir || r->status < 200) /* none, or only an interim 100 Continue */
        return;
    cJSON *j = cJSON_CreateObject();
    const char *method = q->method ? q->method : q->body || q->nparts > 0 ? "POST" : "GET";
    cJSON_AddStringToObject(j, "method", method);
    cJSON_AddStringToObject(j, "path", q->path);
    cJSON_AddNumberToObject(j, "status", (double)r->status);
    record_headers(c, cJSON_AddObjectToObject(j, "headers"));
    bool text = r->len <= RECORD_MAX && memchr(r->body, '\0', r->len) == NULL;
    if (text)
        cJSON_AddStringToObject(j, "body", r->body);
    else
        cJSON_AddBoolToObject(j, "body_omitted", true);
    char path[4096];
    snprintf(path, sizeof path, "%s/%ld-%d.json", dir, (long)getpid(), atomic_fetch_add(&seq, 1));
    char *out = cJSON_PrintUnformatted(j);
    FILE *f = out ? fopen(path, "w") : NULL;
    if (f) {
        fputs(out, f);
        fclose(f);
    }
    free(out);
    cJSON_Delete(j);
}

bool http_do(const struct http_daemon *d, const struct http_req *q, struct http_resp *r)
{
    pthread_once(&curl_once, curl_init_once);
    memset(r, 0, sizeof *r);
    CURL *c = curl_easy_init();
    if (!c)
        return false;
    char url[4096], hdr[256];
    snprintf(url, sizeof url, "%s%s", d->base, q->path);
    struct curl_slist *h = NULL;
    struct sink sink = {0};
    struct source src = {q->body, q->len, 0};
    curl_mime *mime = NULL;
    curl_easy_setopt(c, CURLOPT_URL, url);
    curl_easy_setopt(c, CURLOPT_NOSIGNAL, 1L);
    curl_easy_setopt(c, CURLOPT_TIMEOUT_MS, q->timeout_ms ? q->timeout_ms : 60000L);
    curl_easy_setopt(c, CURLOPT_WRITEFUNCTION, on_body);
    curl_easy_setopt(c, CURLOPT_WRITEDATA, &sink);
    curl_easy_setopt(c, CURLOPT_HEADERFUNCTION, on_header);
    curl_easy_setopt(c, CURLOPT_HEADERDATA, r);
    if (q->content_type) {
        snprintf(hdr, sizeof hdr, "Content-Type: %s", q->content_type);
        h = curl_slist_append(h, hdr);
    }
    if (q->accept) {
        snprintf(hdr, sizeof hdr, "Accept: %s", q->accept);
        h = curl_slist_append(h, hdr);
    }
    if (q->content_encoding) {
        snprintf(hdr, sizeof hdr, "Content-Encoding: %s", q->content_encoding);
        h = curl_slist_append(h, hdr);
    }
    if (q->accept_gzip)
        curl_easy_setopt(c, CURLOPT_ACCEPT_ENCODING, "gzip");
    if (q->nparts > 0) {
        mime = curl_mime_init(c);
        for (int i = 0; i < q->nparts; i++) {
            curl_mimepart *p = curl_mime_addpart(mime);
            curl_mime_name(p, q->parts[i].name);
            curl_mime_data(p, q->parts[i].data, q->parts[i].len);
            if (q->parts[i].filename) {
                /* What curl -F name=@file does: a filename and, for an
                 * unknown extension, application/octet-stream. */
                curl_mime_filename(p, q->parts[i].filename);
                curl_mime_type(p, "application/octet-stream");
            }
        }
        curl_easy_setopt(c, CURLOPT_MIMEPOST, mime);
    } else if (q->body && q->chunked) {
        curl_easy_setopt(c, CURLOPT_POST, 1L);
        curl_easy_setopt(c, CURLOPT_READFUNCTION, on_read);
        curl_easy_setopt(c, CURLOPT_READDATA, &src);
        h = curl_slist_append(h, "Transfer-Encoding: chunked");
    } else if (q->body) {
        curl_easy_setopt(c, CURLOPT_POSTFIELDS, q->body);
        curl_easy_setopt(c, CURLOPT_POSTFIELDSIZE_LARGE, (curl_off_t)q->len);
    }
    if (q->method) {
        if (!strcmp(q->method, "HEAD"))
            curl_easy_setopt(c, CURLOPT_NOBODY, 1L);
        else
            curl_easy_setopt(c, CURLOPT_CUSTOMREQUEST, q->method);
    }
    if (h)
        curl_easy_setopt(c, CURLOPT_HTTPHEADER, h);
    CURLcode rc = curl_easy_perform(c);
    r->curl_code = (int)rc;
    curl_easy_getinfo(c, CURLINFO_RESPONSE_CODE, &r->status);
    char *ct = NULL;
    curl_easy_getinfo(c, CURLINFO_CONTENT_TYPE, &ct);
    if (ct)
        snprintf(r->content_type, sizeof r->content_type, "%s", ct);
    curl_easy_getinfo(c, CURLINFO_TOTAL_TIME, &r->seconds);
    curl_off_t up = 0;
    curl_easy_getinfo(c, CURLINFO_SIZE_UPLOAD_T, &up);
    r->uploaded = (long long)up;
    curl_off_t down = 0;
    curl_easy_getinfo(c, CURLINFO_SIZE_DOWNLOAD_T, &down);
    r->downloaded = (long long)down;
    r->body = sink.data ? sink.data : strdup("");
    r->len = sink.len;
    record_answer(c, q, r);
    curl_slist_free_all(h);
    curl_mime_free(mime);
    curl_easy_cleanup(c);
    return rc == CURLE_OK;
}

long http_get(const struct http_daemon *d, const char *path, struct http_resp *r)
{
    struct http_resp local;
    struct http_req q = {.path = path, .timeout_ms = 10000};
    struct http_resp *out = r ? r : &local;
    http_do(d, &q, out);
    long st = out->status;
    if (!r)
        http_resp_free(&local);
    return st;
}

bool http_problem_code(const struct http_resp *r, char *out, size_t n)
{
    cJSON *doc = r->body ? cJSON_Parse(r->body) : NULL;
    const cJSON *code = cJSON_GetObjectItemCaseSensitive(doc, "code");
    const cJSON *status = cJSON_GetObjectItemCaseSensitive(doc, "status");
    bool ok = cJSON_IsString(code) && cJSON_IsNumber(status) &&
              cJSON_IsString(cJSON_GetObjectItemCaseSensitive(doc, "type")) &&
              cJSON_IsString(cJSON_GetObjectItemCaseSensitive(doc, "title")) &&
              (long)status->valuedouble == r->status;
    if (ok)
        snprintf(out, n, "%s", code->valuestring);
    else if (n)
        out[0] = '\0';
    cJSON_Delete(doc);
    return ok;
}

/* ---------------------------------------------------------------- raw */

static const char *strcasestr_portable(const char *hay, const char *needle)
{
    size_t n = strlen(needle);
    for (; *hay; hay++)
        if (strncasecmp(hay, needle, n) == 0)
            return hay;
    return NULL;
}

int http_raw_connect(int port)
{
    int fd = socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0)
        return -1;
    struct sockaddr_in sa;
    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_port = htons((uint16_t)port);
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd, (struct sockaddr *)&sa, sizeof sa) != 0) {
        close(fd);
        return -1;
    }
    return fd;
}

bool http_raw_send(int fd, const char *p, size_t n)
{
    while (n) {
        ssize_t k = send(fd, p, n, MSG_NOSIGNAL);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return false;
        p += k;
        n -= (size_t)k;
    }
    return true;
}

long http_raw_read(int fd, char *out, size_t cap, double timeout)
{
    size_t got = 0;
    double until = http_now() + timeout;
    while (got + 1 < cap) {
        int left = (int)((until - http_now()) * 1000);
        if (left <= 0)
            break;
        struct pollfd p = {fd, POLLIN, 0};
        if (poll(&p, 1, left) <= 0)
            break;
        ssize_t k = recv(fd, out + got, cap - 1 - got, 0);
        if (k <= 0)
            break;
        got += (size_t)k;
        out[got] = '\0';
        /* Stop after a complete header block with an empty or complete body. */
        const char *eoh = strstr(out, "\r\n\r\n");
        if (eoh) {
            const char *cl = strcasestr_portable(out, "Content-Length:");
            if (cl && cl < eoh && (size_t)(eoh + 4 - out) + (size_t)atol(cl + 15) <= got)
                break;
        }
    }
    out[got] = '\0';
    return (long)got;
}

long http_raw(int port, const char *req, size_t n, char *out, size_t cap, double timeout)
{
    int fd = http_raw_connect(port);
    if (fd < 0)
        return -1;
    http_raw_send(fd, req, n);
    long got = http_raw_read(fd, out, cap, timeout);
    close(fd);
    return got;
}

bool http_raw_send_close(int port, const char *req, size_t n)
{
    int fd = http_raw_connect(port);
    if (fd < 0)
        return false;
    bool ok = http_raw_send(fd, req, n);
    close(fd);
    return ok;
}

int http_raw_status(const char *answer)
{
    if (strncmp(answer, "HTTP/1.", 7) != 0 || strlen(answer) < 12)
        return 0;
    return atoi(answer + 9);
}

char *http_read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    struct sink s = {0};
    char buf[65536];
    size_t k;
    while ((k = fread(buf, 1, sizeof buf, f)) > 0)
        if (on_body(buf, 1, k, &s) != k) {
            free(s.data);
            fclose(f);
            return NULL;
        }
    fclose(f);
    if (!s.data)
        s.data = calloc(1, 1);
    if (len)
        *len = s.len;
    return s.data;
}
