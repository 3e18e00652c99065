/*
 * test_load.c -- the worker pool under pressure, one daemon per scenario:
 * a full queue answers 503 with Retry-After while /livez stays 200 and
 * /readyz says not ready; a client that leaves before its job starts has
 * its job dropped (it never reaches a worker), one that leaves during its
 * job is discarded, and the daemon stays healthy; a job past --job-timeout
 * answers 504; SIGTERM lets running and queued jobs finish with 200, stops
 * accepting and exits 0; past --grace the rest answer 503.
 * The slow job is a generated bumpy height-field grid sent as OBJ text, large
 * enough (about 200k vertices, a solve of about a second here) that a client
 * giving up after 400 ms leaves while its job runs.
 */
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tests/support/http_client.h"
#include "tests/support/testlib.h"

static char *slow_obj; /* a GRID_N x GRID_N vertex grid */
static size_t slow_len;
static char *tiny;
static size_t tiny_len;

#define GRID_N 450

static void make_slow_mesh(int n)
{
    size_t cap = (size_t)n * n * 40 + (size_t)(n - 1) * (n - 1) * 2 * 40, len = 0;
    slow_obj = malloc(cap);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double x = (double)i / (n - 1), y = (double)j / (n - 1);
            len += (size_t)snprintf(slow_obj + len, cap - len, "v %.6f %.6f %.6f\n", x, y,
                                    0.05 * sin(6 * x) * cos(5 * y));
        }
    for (int j = 0; j < n - 1; j++)
        for (int i = 0; i < n - 1; i++) {
            int a = j * n + i + 1, b = a + 1, c = a + n, d = c + 1;
            len += (size_t)snprintf(slow_obj + len, cap - len, "f %d %d %d\nf %d %d %d\n", a, b, d,
                                    a, d, c);
        }
    slow_len = len;
}

/* A value from /metrics ("name value" line), -1 if absent. */
static double metric(const struct http_daemon *d, const char *name)
{
    struct http_resp r;
    double v = -1;
    if (http_get(d, "/metrics", &r) == 200) {
        char key[128];
        snprintf(key, sizeof key, "\n%s ", name);
        const char *p = strstr(r.body, key);
        if (p)
            v = atof(p + strlen(key));
    }
    http_resp_free(&r);
    return v;
}

/* Waits up to timeout seconds for metric(name) == want. */
static bool wait_metric(const struct http_daemon *d, const char *name, double want, double timeout)
{
    double until = http_now() + timeout;
    while (http_now() < until) {
        if (metric(d, name) == want)
            return true;
        http_sleep_ms(20);
    }
    return false;
}

struct call {
    const struct http_daemon *d;
    const char *body;
    size_t len;
    long timeout_ms;
    pthread_t t;
    struct http_resp r;
};

static void *call_main(void *arg)
{
    struct call *c = arg;
    struct http_req q = {.path = "/v1/parameterize",
                         .content_type = "model/obj",
                         .body = c->body,
                         .len = c->len,
                         .timeout_ms = c->timeout_ms};
    http_do(c->d, &q, &c->r);
    return NULL;
}

static void call_start(struct call *c, const struct http_daemon *d, const char *body, size_t len,
                       long timeout_ms)
{
    memset(c, 0, sizeof *c);
    c->d = d;
    c->body = body;
    c->len = len;
    c->timeout_ms = timeout_ms;
    pthread_create(&c->t, NULL, call_main, c);
}

/* With one worker: a slow job a running and a slow job b queued behind it. */
static void start_running_and_queued(const struct http_daemon *d, struct call *a, struct call *b)
{
    call_start(a, d, slow_obj, slow_len, 120000);
    CHECK(wait_metric(d, "anisoparam_workers_busy", 1, 20), "the slow job never ran");
    call_start(b, d, slow_obj, slow_len, 120000);
    CHECK(wait_metric(d, "anisoparam_queue_depth", 1, 20), "the second job never queued");
}

/* POSTs the tiny mesh; returns the status. */
static long post_tiny(const struct http_daemon *d, struct http_resp *r)
{
    struct http_req q = {
        .path = "/v1/parameterize", .content_type = "model/obj", .body = tiny, .len = tiny_len};
    http_do(d, &q, r);
    return r->status;
}

static long call_join(struct call *c)
{
    pthread_join(c->t, NULL);
    return c->r.status;
}

static void test_full_queue_503_while_live(void)
{
    struct http_daemon d;
    const char *args[] = {"--workers", "1", "--queue", "1", NULL};
    CHECK(http_daemon_start(&d, args), "start");
    struct call a, b;
    start_running_and_queued(&d, &a, &b);

    struct http_resp r;
    double t0 = http_now();
    post_tiny(&d, &r);
    char code[64];
    CHECK(r.status == 503, "status %ld", r.status);
    CHECK(http_problem_code(&r, code, sizeof code) && !strcmp(code, "queue_full"), "code %s", code);
    CHECK(atoi(r.retry_after) >= 1, "Retry-After '%s'", r.retry_after);
    CHECK(http_now() - t0 < 1.0, "503 took %.2f s, not at once", http_now() - t0);
    http_resp_free(&r);
    CHECK(http_get(&d, "/livez", NULL) == 200, "livez while full");
    CHECK(http_get(&d, "/readyz", &r) == 503, "readyz while full: %ld", r.status);
    CHECK(atoi(r.retry_after) >= 1, "readyz Retry-After '%s'", r.retry_after);
    http_resp_free(&r);

    CHECK(call_join(&a) == 200, "running job: %ld", a.r.status);
    CHECK(call_join(&b) == 200, "queued job: %ld", b.r.status);
    CHECK(http_get(&d, "/readyz", NULL) == 200, "readyz after the queue drained");
    CHECK(metric(&d, "anisoparam_queue_rejected_total") >= 1, "rejections not counted");
    http_resp_free(&a.r);
    http_resp_free(&b.r);
    CHECK(http_daemon_stop(&d, SIGTERM, 20) == 0, "exit status");
}

static void test_client_gone_before_start_is_dropped(void)
{
    struct http_daemon d;
    const char *args[] = {"--workers", "1", "--queue", "4", NULL};
    CHECK(http_daemon_start(&d, args), "start");
    struct call a, b;
    call_start(&a, &d, slow_obj, slow_len, 120000);
    CHECK(wait_metric(&d, "anisoparam_workers_busy", 1, 20), "the slow job never ran");
    /* b gives up after 300 ms, while its job is still queued behind a. */
    call_start(&b, &d, slow_obj, slow_len, 300);
    call_join(&b);
    CHECK(b.r.curl_code == 28 && b.r.status != 200, "the impatient client got %ld", b.r.status);
    CHECK(wait_metric(&d, "anisoparam_jobs_dropped_total", 1, 5), "job not dropped");
    CHECK(metric(&d, "anisoparam_queue_depth") == 0, "dropped job still queued");
    CHECK(call_join(&a) == 200, "running job: %ld", a.r.status);
    /* Only a's solve ran: the dropped job never reached the worker. */
    http_sleep_ms(100);
    CHECK(metric(&d, "anisoparam_solve_seconds_count") == 1, "solves: %g",
          metric(&d, "anisoparam_solve_seconds_count"));
    struct http_resp r;
    CHECK(post_tiny(&d, &r) == 200, "later request: %ld", r.status);
    http_resp_free(&r);
    http_resp_free(&a.r);
    http_resp_free(&b.r);
    CHECK(http_daemon_stop(&d, SIGTERM, 20) == 0, "exit status");
}

static void test_client_gone_mid_job_is_discarded(void)
{
    struct http_daemon d;
    const char *args[] = {"--workers", "1", NULL};
    CHECK(http_daemon_start(&d, args), "start");
    /* The client gives up 400 ms in, while the worker is solving. */
    struct call c;
    call_start(&c, &d, slow_obj, slow_len, 400);
    call_join(&c);
    CHECK(c.r.curl_code == 28 && c.r.status != 200, "the impatient client got %ld", c.r.status);
    http_resp_free(&c.r);
    CHECK(wait_metric(&d, "anisoparam_jobs_discarded_total", 1, 60), "result not discarded");
    CHECK(metric(&d, "anisoparam_workers_busy") == 0, "worker still busy");
    CHECK(http_get(&d, "/livez", NULL) == 200, "livez after");
    struct http_resp r;
    CHECK(post_tiny(&d, &r) == 200, "later request: %ld", r.status);
    http_resp_free(&r);
    CHECK(http_daemon_stop(&d, SIGTERM, 20) == 0, "exit status");
}

static void test_job_timeout_504(void)
{
    struct http_daemon d;
    const char *args[] = {"--workers", "1", "--job-timeout", "0.3", NULL};
    CHECK(http_daemon_start(&d, args), "start");
    struct http_resp r;
    struct http_req q = {
        .path = "/v1/parameterize", .content_type = "model/obj", .body = slow_obj, .len = slow_len};
    http_do(&d, &q, &r);
    char code[64];
    CHECK(r.status == 504, "status %ld", r.status);
    CHECK(http_problem_code(&r, code, sizeof code) && !strcmp(code, "timeout"), "code %s", code);
    http_resp_free(&r);
    CHECK(http_get(&d, "/livez", NULL) == 200, "livez after a timeout");
    CHECK(metric(&d, "anisoparam_jobs_timed_out_total") == 1, "timeouts not counted");
    CHECK(http_daemon_stop(&d, SIGTERM, 60) == 0, "exit status");
}

static void test_sigterm_finishes_jobs_in_flight(void)
{
    struct http_daemon d;
    /* A grace far above the two jobs' time even on a loaded machine under
     * ASan (the default 30 s was not: the queued job got 503). */
    const char *args[] = {"--workers", "1", "--queue", "4", "--grace", "600", NULL};
    CHECK(http_daemon_start(&d, args), "start");
    struct call a, b;
    start_running_and_queued(&d, &a, &b);
    kill(d.pid, SIGTERM);
    http_sleep_ms(200);
    /* Draining: no new connections. */
    struct http_resp r;
    http_get(&d, "/livez", &r);
    CHECK(r.status == 0, "a new connection was accepted while draining (%ld)", r.status);
    http_resp_free(&r);
    CHECK(call_join(&a) == 200, "running job: %ld", a.r.status);
    CHECK(call_join(&b) == 200, "queued job: %ld", b.r.status);
    CHECK(strstr(a.r.body, "\"uv\"") && strstr(b.r.body, "\"uv\""), "not result documents");
    http_resp_free(&a.r);
    http_resp_free(&b.r);
    CHECK(http_daemon_stop(&d, SIGTERM, 30) == 0, "exit status not 0");
}

static void test_sigterm_past_grace_answers_503(void)
{
    struct http_daemon d;
    const char *args[] = {"--workers", "1", "--queue", "4", "--grace", "0.2", NULL};
    CHECK(http_daemon_start(&d, args), "start");
    struct call a, b;
    start_running_and_queued(&d, &a, &b);
    double t0 = http_now();
    kill(d.pid, SIGTERM);
    call_join(&b);
    char code[64];
    CHECK(b.r.status == 503, "queued job: %ld", b.r.status);
    CHECK(http_problem_code(&b.r, code, sizeof code) && !strcmp(code, "shutting_down"), "code %s",
          code);
    call_join(&a);
    CHECK(a.r.status == 503 || a.r.status == 200, "running job: %ld", a.r.status);
    int st = http_daemon_stop(&d, SIGTERM, 30);
    CHECK(st == 0, "exit status %d", st);
    CHECK(http_now() - t0 < 10, "stop took %.1f s", http_now() - t0);
    http_resp_free(&a.r);
    http_resp_free(&b.r);
}

static void test_upload_ending_past_grace_answers_503(void)
{
    /* An upload still arriving when the grace period ends: its job must not
     * start (its connection would still be suspended when the daemon
     * stops); it is answered 503 and the daemon exits 0. A slow job keeps
     * the one worker busy meanwhile. */
    struct http_daemon d;
    const char *args[] = {"--workers", "1", "--queue", "4", "--grace", "0.3", NULL};
    CHECK(http_daemon_start(&d, args), "start");
    struct call a;
    call_start(&a, &d, slow_obj, slow_len, 120000);
    CHECK(wait_metric(&d, "anisoparam_workers_busy", 1, 20), "the slow job never ran");
    char head[256];
    int k = snprintf(head, sizeof head,
                     "POST /v1/parameterize HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\n"
                     "Content-Length: %zu\r\n\r\n",
                     slow_len);
    int fd = http_raw_connect(d.port);
    CHECK(fd >= 0, "connect");
    size_t half = slow_len / 2;
    CHECK(http_raw_send(fd, head, (size_t)k) && http_raw_send(fd, slow_obj, half), "first half");
    /* Its headers are in (a request that starts after SIGTERM is refused). */
    CHECK(wait_metric(&d, "anisoparam_parameterize_in_flight", 2, 10), "the upload never began");
    double t0 = http_now();
    kill(d.pid, SIGTERM);
    http_sleep_ms(1000); /* the grace period (0.3 s) is over */
    bool sent = http_raw_send(fd, slow_obj + half, slow_len - half);
    int send_errno = errno;
    char answer[4096];
    http_raw_read(fd, answer, sizeof answer, 10);
    close(fd);
    if (!sent) {
        char *log = http_daemon_log(&d);
        fprintf(stderr, "# second half: %s after %.2f s; daemon log:\n%s\n", strerror(send_errno),
                http_now() - t0, log);
        free(log);
    }
    CHECK(sent, "second half not sent");
    CHECK(http_raw_status(answer) == 503, "late upload answered: %.80s", answer);
    CHECK(strstr(answer, "shutting_down") != NULL, "not shutting_down: %.300s", answer);
    call_join(&a);
    CHECK(a.r.status == 503 || a.r.status == 200, "running job: %ld", a.r.status);
    http_resp_free(&a.r);
    int st = http_daemon_stop(&d, SIGTERM, 30);
    CHECK(st == 0, "exit status %d", st);
    CHECK(http_now() - t0 < 10, "stop took %.1f s", http_now() - t0);
}

static const struct test_case cases[] = {
    {"full queue answers 503 + Retry-After at once; livez 200, readyz 503",
     test_full_queue_503_while_live},
    {"a client gone before its job started: job dropped, never solved",
     test_client_gone_before_start_is_dropped},
    {"a client gone mid-job: result discarded, daemon healthy",
     test_client_gone_mid_job_is_discarded},
    {"a job past --job-timeout answers 504", test_job_timeout_504},
    {"SIGTERM: running and queued jobs finish with 200, exit 0",
     test_sigterm_finishes_jobs_in_flight},
    {"SIGTERM past --grace: the rest answer 503, exit 0", test_sigterm_past_grace_answers_503},
    {"an upload ending past --grace answers 503, exit 0",
     test_upload_ending_past_grace_answers_503},
};

int main(int argc, char **argv)
{
    make_slow_mesh(GRID_N);
    tiny = http_read_file("tests/data/http_tiny.obj", &tiny_len);
    if (!tiny) {
        printf("0 passed, 1 failed\n");
        return 1;
    }
    int rc = test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
    free(slow_obj);
    free(tiny);
    return rc;
}
