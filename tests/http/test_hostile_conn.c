/*
 * test_hostile_conn.c -- slow and greedy clients against the real daemon,
 * over real sockets from several loopback addresses (all of 127/8 is
 * loopback on Linux), with bounded counts and times.
 * Properties: trickling headers are closed at --header-timeout however the
 * bytes trickle, and the caps --max-connections-per-ip and --max-connections
 * refuse the excess, each counted in /metrics and logged at most once a
 * second; meanwhile a request from another address is answered; a body
 * slower than --body-min-rate is closed, one at the rate is answered; a
 * kept-alive connection trickling its next request line is closed too; the
 * soft file-descriptor limit is raised and sets --max-connections.
 * The latencies and lifetimes are printed as figures, never asserted
 * against a tight bound.
 */
#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include "tests/support/http_client.h"
#include "tests/support/testlib.h"

#define SLACK 1.5 /* seconds past a deadline a close may take (sweeps, a busy machine) */

/* A connection to 127.0.0.1:port from the address src; -1 on failure. */
static int connect_from(const char *src, int port)
{
    int fd = socket(AF_INET, SOCK_STREAM, 0);
    struct sockaddr_in a, b;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    a.sin_family = b.sin_family = AF_INET;
    inet_pton(AF_INET, src, &a.sin_addr);
    b.sin_port = htons((uint16_t)port);
    b.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd < 0)
        return -1;
    if (bind(fd, (struct sockaddr *)&a, sizeof a) != 0 ||
        connect(fd, (struct sockaddr *)&b, sizeof b) != 0) {
        close(fd);
        return -1;
    }
    return fd;
}

/* One request from src on a new connection; the status (0: none), and the
 * seconds it took. */
static int request_from(const char *src, int port, const char *path, double *seconds)
{
    char req[256], out[8192];
    double t0 = http_now();
    int fd = connect_from(src, port);
    if (fd < 0)
        return 0;
    int n =
        snprintf(req, sizeof req, "GET %s HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", path);
    long got = http_raw_send(fd, req, (size_t)n) ? http_raw_read(fd, out, sizeof out, 5) : 0;
    close(fd);
    *seconds = http_now() - t0;
    return got > 0 ? http_raw_status(out) : 0;
}

/* A counter of /metrics (-1 when absent). */
static long metric(const struct http_daemon *d, const char *name)
{
    struct http_resp r;
    long v = -1;
    if (http_get(d, "/metrics", &r) == 200) {
        char key[128];
        snprintf(key, sizeof key, "\n%s ", name);
        const char *p = strstr(r.body, key);
        v = p ? atol(p + strlen(key)) : -1;
    }
    http_resp_free(&r);
    return v;
}

/* The lines of the log with needle; *events: the sum of their "(N since"
 * counts. */
static int count_lines(const char *log, const char *needle, long *events)
{
    int n = 0;
    *events = 0;
    for (const char *p = log; (p = strstr(p, needle)); p++) {
        const char *c = strstr(p, " (");
        *events += c ? atol(c + 2) : 0;
        n++;
    }
    return n;
}

/* ------------------------------------------------------------------ */
/* tricklers: connections that send a byte now and then */

struct trickler {
    int fd;
    char src[20];
    double opened, closed; /* closed: when the server closed it (0: not yet) */
    bool answered;         /* the server sent bytes */
};

/* Opens t on a connection from src and sends head (a request cut short). */
static void trickler_open(struct trickler *t, const char *src, int port, const char *head)
{
    memset(t, 0, sizeof *t);
    snprintf(t->src, sizeof t->src, "%s", src);
    t->opened = http_now();
    t->fd = connect_from(src, port);
    if (t->fd < 0 || !http_raw_send(t->fd, head, strlen(head)))
        t->closed = http_now();
}

/* What came on t's socket: an answer, or the end (closed by the server). */
static void trickler_read(struct trickler *t)
{
    char b[4096];
    ssize_t k = recv(t->fd, b, sizeof b, MSG_DONTWAIT);
    if (k > 0) {
        t->answered = true;
        return;
    }
    if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR))
        return;
    t->closed = http_now();
    close(t->fd);
    t->fd = -1;
}

/* For secs (or until every one is closed), sends piece on each open
 * connection every `every` seconds and notes when the server closes them. */
static void trickle(struct trickler *t, int n, const char *piece, double secs, double every)
{
    struct pollfd *p = calloc((size_t)n, sizeof *p);
    double end = http_now() + secs, next = http_now() + every;
    for (;;) {
        int open = 0;
        for (int i = 0; i < n; i++) {
            p[i].fd = t[i].closed ? -1 : t[i].fd;
            p[i].events = POLLIN;
            open += !t[i].closed;
        }
        double now = http_now();
        if (!open || now >= end)
            break;
        double until = next < end ? next : end;
        if (poll(p, (nfds_t)n, (int)((until - now) * 1000) + 1) > 0)
            for (int i = 0; i < n; i++)
                if (p[i].fd >= 0 && p[i].revents)
                    trickler_read(&t[i]);
        if (http_now() >= next) {
            for (int i = 0; i < n; i++)
                if (!t[i].closed && send(t[i].fd, piece, strlen(piece), MSG_NOSIGNAL) < 0)
                    trickler_read(&t[i]);
            next += every;
        }
    }
    free(p);
}

static void tricklers_close(struct trickler *t, int n)
{
    for (int i = 0; i < n; i++)
        if (t[i].fd >= 0)
            close(t[i].fd);
}

/* ------------------------------------------------------------------ */
/* a prober: GET /livez from its own address, over and over */

struct prober {
    int port;
    atomic_bool stop;
    int sent, answered;
    double worst, total;
    pthread_t th;
};

static void *prober_main(void *arg)
{
    struct prober *p = arg;
    while (!atomic_load(&p->stop)) {
        double s;
        int st = request_from("127.0.0.3", p->port, "/livez", &s);
        p->sent++;
        if (st == 200) {
            p->answered++;
            p->total += s;
            p->worst = s > p->worst ? s : p->worst;
        }
        http_sleep_ms(100);
    }
    return NULL;
}

/* ------------------------------------------------------------------ */

/* The figures at full size: AP_TRICKLE_FULL=1 runs 1000 + 1000
 * tricklers, a byte every 3 s, at the defaults (a 10 s deadline, 32 per
 * address); about 15 s. */
static struct {
    int from_one;  /* from 127.0.0.2 */
    int from_many; /* over 127.0.1.1 .. 127.0.1.50 */
    int per_ip;
    double deadline, every;
} scale = {200, 200, 8, 2, 0.3};

static void test_trickling_headers(void)
{
    struct http_daemon d;
    char cap[16], deadline[16];
    if (getenv("AP_TRICKLE_FULL") && atoi(getenv("AP_TRICKLE_FULL")) > 0) {
        scale.from_one = scale.from_many = 1000;
        scale.per_ip = 32;
        scale.deadline = 10;
        scale.every = 3;
    }
    snprintf(cap, sizeof cap, "%d", scale.per_ip);
    snprintf(deadline, sizeof deadline, "%g", scale.deadline);
    const char *args[] = {"--header-timeout",
                          deadline,
                          "--max-connections-per-ip",
                          cap,
                          "--max-connections",
                          "4000",
                          "--workers",
                          "1",
                          NULL};
    CHECK(http_daemon_start(&d, args), "start");
    struct prober pr = {.port = d.port};
    atomic_init(&pr.stop, false);
    pthread_create(&pr.th, NULL, prober_main, &pr);
    int n = scale.from_one + scale.from_many;
    struct trickler *t = calloc((size_t)n, sizeof *t);
    double t0 = http_now();
    for (int i = 0; i < n; i++) {
        char src[20];
        if (i < scale.from_one)
            snprintf(src, sizeof src, "127.0.0.2");
        else
            snprintf(src, sizeof src, "127.0.1.%d", 1 + (i - scale.from_one) % 50);
        trickler_open(&t[i], src, d.port, "GET /livez HTTP/1.1\r\nHost: x\r\nX-Slow: ");
    }
    /* A byte every 0.3 s: far inside --idle-timeout, so only the header
     * deadline can close them. */
    trickle(t, n, "a", scale.deadline + 3 * SLACK, scale.every);
    atomic_store(&pr.stop, true);
    pthread_join(pr.th, NULL);
    double elapsed = http_now() - t0;

    int long_one = 0, long_many = 0, open = 0, answered = 0;
    double min_life = 1e9, max_life = 0, sum_life = 0;
    for (int i = 0; i < n; i++) {
        double life = t[i].closed ? t[i].closed - t[i].opened : 1e9;
        open += !t[i].closed;
        answered += t[i].answered;
        if (life < scale.deadline / 2)
            continue; /* refused at once */
        *(i < scale.from_one ? &long_one : &long_many) += 1;
        min_life = life < min_life ? life : min_life;
        max_life = life > max_life ? life : max_life;
        sum_life += life;
    }
    int lived = long_one + long_many;
    printf("# %d tricklers: %d from 127.0.0.2 and %d from 50 addresses were held; lifetimes %.2f "
           "/ %.2f / %.2f s (min/mean/max, deadline %g s)\n",
           n, long_one, long_many, min_life, lived ? sum_life / lived : 0, max_life,
           scale.deadline);
    printf("# meanwhile %d of %d GET /livez from 127.0.0.3 answered, mean %.1f ms, worst %.1f ms\n",
           pr.answered, pr.sent, pr.answered ? 1000 * pr.total / pr.answered : 0, 1000 * pr.worst);
    CHECK(open == 0, "%d connections still open after %.1f s", open, elapsed);
    CHECK(answered == 0, "%d trickling headers were answered", answered);
    CHECK(long_one == scale.per_ip, "%d connections from one address held, the cap is %d", long_one,
          scale.per_ip);
    CHECK(long_many == scale.from_many, "%d of %d connections from 50 addresses held", long_many,
          scale.from_many);
    CHECK(max_life <= scale.deadline + SLACK, "a trickler lived %.2f s (deadline %g s)", max_life,
          scale.deadline);
    CHECK(pr.sent >= 5 && pr.answered == pr.sent, "%d of %d probes answered", pr.answered, pr.sent);
    tricklers_close(t, n);
    free(t);
    CHECK(metric(&d, "anisoparam_connections_refused_per_ip_total") ==
              scale.from_one - scale.per_ip,
          "per-address refusals: %ld", metric(&d, "anisoparam_connections_refused_per_ip_total"));
    CHECK(metric(&d, "anisoparam_connections_header_timeout_total") == lived,
          "header timeouts: %ld, %d held",
          metric(&d, "anisoparam_connections_header_timeout_total"), lived);
    char *log = http_daemon_log(&d);
    long refusals, timeouts;
    int refusal_lines = count_lines(log, "refused: --max-connections-per-ip", &refusals);
    int timeout_lines = count_lines(log, "request header not complete", &timeouts);
    /* The refusals were seconds ago: every one is in a line by now. */
    CHECK(refusals == scale.from_one - scale.per_ip, "the log's lines count %ld refusals",
          refusals);
    CHECK(refusal_lines >= 1 && refusal_lines <= elapsed + 2, "%d refusal lines in %.1f s",
          refusal_lines, elapsed);
    CHECK(timeout_lines >= 1 && timeout_lines <= elapsed + 2, "%d timeout lines in %.1f s",
          timeout_lines, elapsed);
    free(log);
    CHECK(http_daemon_stop(&d, 0, 10) == 0, "exit status");
}

/* A POST of `length` bytes; its head only. */
static void post_head(char *out, size_t n, size_t length)
{
    snprintf(out, n,
             "POST /v1/parameterize HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\n"
             "Content-Length: %zu\r\n\r\n",
             length);
}

static void test_slow_body(void)
{
    struct http_daemon d;
    const char *args[] = {
        "--header-timeout", "1", "--body-min-rate", "2000", "--workers", "1", NULL};
    CHECK(http_daemon_start(&d, args), "start");
    char head[256];
    struct trickler t[2];
    /* 20 bytes every 0.2 s (100 bytes/s) of a 100000-byte body. */
    post_head(head, sizeof head, 100000);
    trickler_open(&t[0], "127.0.0.4", d.port, head);
    trickle(&t[0], 1, "# twenty bytes ....\n", 1 + 2 * SLACK, 0.2);
    double slow_life = t[0].closed ? t[0].closed - t[0].opened : -1;
    printf("# a body at 100 bytes/s (minimum 2000, grace 1 s) was closed after %.2f s\n",
           slow_life);
    CHECK(t[0].closed && !t[0].answered, "the slow body was %s",
          t[0].answered ? "answered" : "not closed");
    CHECK(slow_life <= 1 + SLACK, "closed after %.2f s", slow_life);
    /* 300 bytes every 0.1 s (3000 bytes/s) for 3 s, past the grace. */
    post_head(head, sizeof head, 9000);
    trickler_open(&t[1], "127.0.0.4", d.port, head);
    char piece[301];
    memset(piece, '#', 299);
    piece[299] = '\n';
    piece[300] = '\0';
    trickle(&t[1], 1, piece, 5, 0.1);
    CHECK(t[1].answered, "a body at 3000 bytes/s was %s", t[1].closed ? "closed" : "not answered");
    tricklers_close(t, 2);
    CHECK(metric(&d, "anisoparam_connections_body_too_slow_total") == 1, "slow bodies: %ld",
          metric(&d, "anisoparam_connections_body_too_slow_total"));
    CHECK(http_daemon_stop(&d, 0, 10) == 0, "exit status");
}

#define CAP 10

static void test_max_connections(void)
{
    struct http_daemon d;
    char cap[16];
    snprintf(cap, sizeof cap, "%d", CAP);
    const char *args[] = {"--max-connections",
                          cap,
                          "--header-timeout",
                          "1.5",
                          "--max-connections-per-ip",
                          "0",
                          "--workers",
                          "1",
                          NULL};
    CHECK(http_daemon_start(&d, args), "start");
    struct trickler t[CAP];
    for (int i = 0; i < CAP; i++) {
        char src[20];
        snprintf(src, sizeof src, "127.0.2.%d", i + 1);
        trickler_open(&t[i], src, d.port, "GET /livez HTTP/1.1\r\n");
    }
    http_sleep_ms(200);
    double s;
    int refused = request_from("127.0.2.100", d.port, "/livez", &s);
    CHECK(refused == 0, "past the cap, a request was answered %d", refused);
    trickle(t, CAP, "X", 1.5 + 2 * SLACK, 0.3);
    int open = 0;
    double worst = 0;
    for (int i = 0; i < CAP; i++) {
        open += !t[i].closed;
        double life = t[i].closed - t[i].opened;
        worst = t[i].closed && life > worst ? life : worst;
    }
    CHECK(open == 0, "%d still open", open);
    CHECK(worst <= 1.5 + SLACK, "one lived %.2f s", worst);
    /* The client sees the end at once; the daemon forgets the connection a
     * moment later: a few tries. */
    int st = 0;
    for (int i = 0; i < 20 && st != 200; i++, http_sleep_ms(100))
        st = request_from("127.0.2.100", d.port, "/livez", &s);
    CHECK(st == 200, "after the deadline freed the cap: %d", st);
    tricklers_close(t, CAP);
    CHECK(metric(&d, "anisoparam_connections_refused_max_total") >= 1, "refusals: %ld",
          metric(&d, "anisoparam_connections_refused_max_total"));
    CHECK(http_daemon_stop(&d, 0, 10) == 0, "exit status");
}

static void test_keepalive_trickle(void)
{
    struct http_daemon d;
    const char *args[] = {"--header-timeout", "1", "--idle-timeout", "2", "--workers", "1", NULL};
    CHECK(http_daemon_start(&d, args), "start");
    const char req[] = "GET /livez HTTP/1.1\r\nHost: x\r\n\r\n";
    char out[4096];
    int fd = connect_from("127.0.0.5", d.port);
    CHECK(fd >= 0, "connect");
    /* Two requests on one connection, the second 1.5 s after it opened (past
     * a header deadline counted from the start): keep-alive works. */
    CHECK(http_raw_send(fd, req, sizeof req - 1) && http_raw_read(fd, out, sizeof out, 5) > 0 &&
              http_raw_status(out) == 200,
          "first: %.60s", out);
    http_sleep_ms(1500);
    CHECK(http_raw_send(fd, req, sizeof req - 1) && http_raw_read(fd, out, sizeof out, 5) > 0 &&
              http_raw_status(out) == 200,
          "second on the same connection: %.60s", out);
    /* Then a request line trickled a byte every 0.3 s: libmicrohttpd's idle
     * timeout restarts on each; the guard closes it by idle + header (3 s). */
    struct trickler t = {.fd = fd, .opened = http_now()};
    trickle(&t, 1, "G", 3 + 2 * SLACK, 0.3);
    printf("# a request line trickled after an answer was closed %.2f s after the answer "
           "(deadline 2 + 1 s)\n",
           t.closed ? t.closed - t.opened : -1);
    CHECK(t.closed && !t.answered && t.closed - t.opened <= 3 + SLACK, "%s after %.2f s",
          t.closed ? "closed" : "open", http_now() - t.opened);
    if (t.fd >= 0)
        close(t.fd);
    CHECK(metric(&d, "anisoparam_connections_header_timeout_total") == 1, "header timeouts: %ld",
          metric(&d, "anisoparam_connections_header_timeout_total"));
    CHECK(http_daemon_stop(&d, 0, 10) == 0, "exit status");
}

static void test_fd_limit_default(void)
{
    /* The test's own soft limit lowered: the daemon raises it to the hard
     * limit and takes its default --max-connections from that. */
    struct rlimit rl, low;
    getrlimit(RLIMIT_NOFILE, &rl);
    low = rl;
    low.rlim_cur = rl.rlim_max > 512 ? 512 : rl.rlim_max;
    setrlimit(RLIMIT_NOFILE, &low);
    struct http_daemon d;
    bool started = http_daemon_start(&d, NULL);
    setrlimit(RLIMIT_NOFILE, &rl);
    CHECK(started, "start");
    char path[64], line[256], want[96];
    snprintf(path, sizeof path, "/proc/%d/limits", (int)d.pid);
    FILE *f = fopen(path, "r");
    unsigned long long soft = 0, hard = 0;
    while (f && fgets(line, sizeof line, f))
        if (!strncmp(line, "Max open files", 14))
            sscanf(line + 14, "%llu %llu", &soft, &hard);
    if (f)
        fclose(f);
    CHECK(hard > 0 && soft == hard, "the daemon's soft limit %llu, hard %llu", soft, hard);
    unsigned long long expect = hard > (1ull << 20) ? 1ull << 20 : hard;
    snprintf(want, sizeof want, "at most %llu connections, 32 per address", expect - 128);
    char *log = http_daemon_log(&d);
    CHECK(strstr(log, want) != NULL, "no '%s' in the log", want);
    free(log);
    CHECK(http_daemon_stop(&d, 0, 10) == 0, "exit status");
}

static const struct test_case cases[] = {
    {"trickling headers: caps refuse, the deadline closes, others are answered",
     test_trickling_headers},
    {"a body under --body-min-rate is closed; one over it is answered", test_slow_body},
    {"--max-connections refuses past the cap until the deadline frees it", test_max_connections},
    {"keep-alive works, and a trickled next request line is closed", test_keepalive_trickle},
    {"the soft fd limit is raised; --max-connections defaults to it less 128",
     test_fd_limit_default},
};

int main(int argc, char **argv)
{
    return test_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
