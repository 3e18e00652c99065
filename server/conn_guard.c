/*
 * conn_guard.c -- see conn_guard.h.
 *
 * One mutex guards the list of connections, the per-address counts and the
 * log throttles; it is taken once per connection event and once per body
 * piece, and by the sweeper every SWEEP_MS. libmicrohttpd calls the
 * "closed" notification before it closes the socket, and the sweeper calls
 * shutdown() under the mutex on listed connections only, so it never
 * touches a descriptor that was closed and reused.
 */
#include "server/conn_guard.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "server/job.h"
#include "server/log.h"

#define SWEEP_MS 100
#define NBUCKETS 1024

/* T_IDLE: a keep-alive connection after an answer, until the next request
 * line is in. libmicrohttpd closes it after --idle-timeout without a byte;
 * the guard after --idle-timeout + --header-timeout whatever the bytes (a
 * request line trickled), so an idle close stays libmicrohttpd's and the
 * guard's is always a trickle. */
enum track_state { T_HEADER, T_BODY, T_BUSY, T_IDLE };

/* Open connections from one address. */
struct ip_count {
    struct ip_count *next;
    unsigned char addr[16];
    int len; /* 4 or 16 */
    int n;
};

struct track {
    struct track *prev, *next;
    struct srv_guard *g;
    struct ip_count *ip;
    int fd;
    enum track_state state;
    double since; /* when the state began (the clock of its deadline) */
    unsigned long long body_bytes;
    bool closing; /* shut down by the guard */
    struct srv_uri_note note;
};

enum limit_kind { L_HEADER, L_BODY, L_MAX, L_PER_IP, L_COUNT };

static const struct {
    enum srv_event ev;
    const char *what;
} limits[L_COUNT] = {
    [L_HEADER] = {SRV_EV_HEADER_TIMEOUT, "closed: request header not complete in --header-timeout"},
    [L_BODY] = {SRV_EV_BODY_TOO_SLOW, "closed: request body slower than --body-min-rate"},
    [L_MAX] = {SRV_EV_MAX_CONNECTIONS, "refused: --max-connections are open"},
    [L_PER_IP] = {SRV_EV_MAX_PER_IP, "refused: --max-connections-per-ip are open from one address"},
};

struct srv_guard {
    pthread_mutex_t mu;
    pthread_cond_t wake;
    pthread_t sweeper;
    bool stop;
    struct srv_metrics *metrics;
    double header_timeout, idle_timeout, body_rate;
    int max_connections, max_per_ip;
    struct track *head;
    int connections;
    struct ip_count *buckets[NBUCKETS];
    struct {
        double last;                    /* when the last line of this kind was written */
        unsigned long count;            /* events since */
        char who[INET6_ADDRSTRLEN + 8]; /* the latest one's address */
    } throttle[L_COUNT];
};

/* ------------------------------------------------------------------ */
/* addresses */

/* The address bytes of sa (IPv4-mapped IPv6 as IPv4); 0 if neither. */
static int addr_key(const struct sockaddr *sa, unsigned char out[16])
{
    static const unsigned char mapped[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xff, 0xff};
    if (sa && sa->sa_family == AF_INET) {
        memcpy(out, &((const struct sockaddr_in *)sa)->sin_addr, 4);
        return 4;
    }
    if (sa && sa->sa_family == AF_INET6) {
        const unsigned char *a = ((const struct sockaddr_in6 *)sa)->sin6_addr.s6_addr;
        bool v4 = !memcmp(a, mapped, sizeof mapped);
        memcpy(out, v4 ? a + 12 : a, v4 ? 4 : 16);
        return v4 ? 4 : 16;
    }
    return 0;
}

static void addr_text(const unsigned char *a, int len, char *out, size_t n)
{
    if (!len || !inet_ntop(len == 4 ? AF_INET : AF_INET6, a, out, (socklen_t)n))
        snprintf(out, n, "an unknown address");
}

static unsigned bucket_of(const unsigned char *a, int len)
{
    uint32_t h = 2166136261u; /* FNV-1a */
    for (int i = 0; i < len; i++)
        h = (h ^ a[i]) * 16777619u;
    return h % NBUCKETS;
}

/* The count for an address; create: add a zero entry when there is none. */
static struct ip_count *ip_find(struct srv_guard *g, const unsigned char *a, int len, bool create)
{
    struct ip_count **b = &g->buckets[bucket_of(a, len)];
    for (struct ip_count *e = *b; e; e = e->next)
        if (e->len == len && !memcmp(e->addr, a, (size_t)len))
            return e;
    struct ip_count *e = create ? calloc(1, sizeof *e) : NULL;
    if (e) {
        memcpy(e->addr, a, (size_t)len);
        e->len = len;
        e->next = *b;
        *b = e;
    }
    return e;
}

static void ip_release(struct srv_guard *g, struct ip_count *e)
{
    if (!e || --e->n > 0)
        return;
    struct ip_count **p = &g->buckets[bucket_of(e->addr, e->len)];
    while (*p != e)
        p = &(*p)->next;
    *p = e->next;
    free(e);
}

/* ------------------------------------------------------------------ */
/* limits: counted, and logged at most once a second per kind */

/* Writes kind k's line if it has events and its last line is a second old.
 * The sweeper calls it too, so the events after a line are reported. */
static void flush_line(struct srv_guard *g, enum limit_kind k, double now)
{
    if (!g->throttle[k].count || now - g->throttle[k].last < 1.0)
        return;
    char msg[256];
    snprintf(msg, sizeof msg, "%s (%lu since the last such line; latest from %s)", limits[k].what,
             g->throttle[k].count, g->throttle[k].who);
    srv_log_event(msg);
    g->throttle[k].last = now;
    g->throttle[k].count = 0;
}

static void hit(struct srv_guard *g, enum limit_kind k, const unsigned char *a, int len)
{
    srv_metrics_event(g->metrics, limits[k].ev);
    g->throttle[k].count++;
    addr_text(a, len, g->throttle[k].who, sizeof g->throttle[k].who);
    flush_line(g, k, srv_now());
}

/* Which cap a new connection from ip (NULL: none yet) would pass, or -1. */
static int over_cap(const struct srv_guard *g, const struct ip_count *ip)
{
    if (g->connections >= g->max_connections)
        return L_MAX;
    if (g->max_per_ip > 0 && ip && ip->n >= g->max_per_ip)
        return L_PER_IP;
    return -1;
}

enum MHD_Result srv_guard_accept(void *cls, const struct sockaddr *addr, socklen_t addrlen)
{
    struct srv_guard *g = cls;
    unsigned char a[16];
    int len = addr_key(addr, a);
    (void)addrlen;
    pthread_mutex_lock(&g->mu);
    int k = over_cap(g, len ? ip_find(g, a, len, false) : NULL);
    if (k >= 0)
        hit(g, (enum limit_kind)k, a, len);
    pthread_mutex_unlock(&g->mu);
    return k >= 0 ? MHD_NO : MHD_YES;
}

/* ------------------------------------------------------------------ */
/* connections */

static struct track *track_of(struct MHD_Connection *conn)
{
    const union MHD_ConnectionInfo *ci =
        MHD_get_connection_info(conn, MHD_CONNECTION_INFO_SOCKET_CONTEXT);
    return ci ? ci->socket_context : NULL;
}

/* Under the mutex: lists t and counts it; false when a cap is already full
 * (two threads accepted at once past srv_guard_accept). */
static bool track_add(struct srv_guard *g, struct track *t, const unsigned char *a, int len)
{
    struct ip_count *ip = len ? ip_find(g, a, len, true) : NULL;
    int k = over_cap(g, ip);
    t->ip = ip;
    if (ip)
        ip->n++;
    t->next = g->head;
    if (g->head)
        g->head->prev = t;
    g->head = t;
    g->connections++;
    if (k < 0)
        return true;
    hit(g, (enum limit_kind)k, a, len);
    return false;
}

static void started(struct srv_guard *g, struct MHD_Connection *conn, void **socket_context)
{
    const union MHD_ConnectionInfo *fd =
        MHD_get_connection_info(conn, MHD_CONNECTION_INFO_CONNECTION_FD);
    const union MHD_ConnectionInfo *ad =
        MHD_get_connection_info(conn, MHD_CONNECTION_INFO_CLIENT_ADDRESS);
    struct track *t = calloc(1, sizeof *t);
    *socket_context = t;
    if (!t) {
        if (fd)
            shutdown(fd->connect_fd, SHUT_RDWR); /* untracked: not kept */
        return;
    }
    unsigned char a[16];
    int len = addr_key(ad ? ad->client_addr : NULL, a);
    t->g = g;
    t->fd = fd ? fd->connect_fd : -1;
    t->state = T_HEADER;
    t->since = srv_now();
    pthread_mutex_lock(&g->mu);
    if (!track_add(g, t, a, len) && t->fd >= 0) {
        t->closing = true;
        shutdown(t->fd, SHUT_RDWR);
    }
    pthread_mutex_unlock(&g->mu);
}

static void closed(struct srv_guard *g, struct track *t)
{
    pthread_mutex_lock(&g->mu);
    if (t->prev)
        t->prev->next = t->next;
    else
        g->head = t->next;
    if (t->next)
        t->next->prev = t->prev;
    g->connections--;
    ip_release(g, t->ip);
    pthread_mutex_unlock(&g->mu);
    free(t);
}

void srv_guard_notify(void *cls, struct MHD_Connection *conn, void **socket_context,
                      enum MHD_ConnectionNotificationCode code)
{
    if (code == MHD_CONNECTION_NOTIFY_STARTED)
        started(cls, conn, socket_context);
    else if (code == MHD_CONNECTION_NOTIFY_CLOSED && *socket_context)
        closed(cls, *socket_context);
}

/* Moves the connection's request to state st (and restarts its clock). */
static void set_state(struct MHD_Connection *conn, enum track_state st)
{
    struct track *t = track_of(conn);
    if (!t)
        return;
    pthread_mutex_lock(&t->g->mu);
    if (t->state != st) {
        t->state = st;
        t->since = srv_now();
        t->body_bytes = 0;
    }
    pthread_mutex_unlock(&t->g->mu);
}

void srv_guard_headers_in(struct MHD_Connection *conn)
{
    set_state(conn, T_BODY);
}

void srv_guard_body_done(struct MHD_Connection *conn)
{
    set_state(conn, T_BUSY);
}

void srv_guard_request_done(struct MHD_Connection *conn)
{
    set_state(conn, T_IDLE);
}

void srv_guard_body_bytes(struct MHD_Connection *conn, size_t n)
{
    struct track *t = track_of(conn);
    if (!t)
        return;
    pthread_mutex_lock(&t->g->mu);
    t->body_bytes += n;
    pthread_mutex_unlock(&t->g->mu);
}

int srv_guard_connections(struct srv_guard *g)
{
    pthread_mutex_lock(&g->mu);
    int n = g->connections;
    pthread_mutex_unlock(&g->mu);
    return n;
}

/* ------------------------------------------------------------------ */
/* the raw URL */

static bool is_hex(char c)
{
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}

static int hex_value(char c)
{
    return c <= '9' ? c - '0' : (c | 0x20) - 'a' + 10;
}

/* The two hex digits at h decode to NUL, or (in the path) to any control
 * byte: a path with one can only be a probe, and NUL would end it early. */
static bool control_escape(const char *h, bool in_query)
{
    int v = hex_value(h[0]) * 16 + hex_value(h[1]);
    return v == 0 || (!in_query && (v < 0x20 || v == 0x7f));
}

/* libmicrohttpd hands the URL over before it splits the query in place
 * (connection.c, parse_initial_message_line): the text is the connection's
 * own writable buffer. Ending the query after SRV_MAX_QUERY_ARGS arguments
 * there is the one way to keep it from parsing thousands of them into its
 * memory pool and dropping the connection; the request is then refused 414
 * by the framing checks with the count noted here. */
void *srv_guard_uri(void *cls, const char *uri, struct MHD_Connection *conn)
{
    struct track *t = track_of(conn);
    (void)cls;
    if (!t || !uri)
        return NULL;
    pthread_mutex_lock(&t->g->mu);
    if (t->state == T_IDLE) { /* the next request: its header's clock starts */
        t->state = T_HEADER;
        t->since = srv_now();
    }
    pthread_mutex_unlock(&t->g->mu);
    struct srv_uri_note *n = &t->note;
    memset(n, 0, sizeof *n);
    char *cut = NULL;
    const char *q = strchr(uri, '?');
    if (q)
        n->query_args = 1;
    for (const char *p = uri; *p; p++) {
        unsigned char c = (unsigned char)*p;
        bool in_query = q && p > q;
        if (c < 0x20 || c == 0x7f)
            n->nul = true;
        if (c == '%' && !(is_hex(p[1]) && is_hex(p[2])))
            n->bad_escape = true;
        else if (c == '%' && control_escape(p + 1, in_query))
            n->nul = true;
        if (in_query && c == '&' && ++n->query_args == SRV_MAX_QUERY_ARGS + 1)
            cut = (char *)p;
    }
    n->length = strlen(uri);
    if (cut)
        *cut = '\0';
    return NULL;
}

const struct srv_uri_note *srv_guard_uri_note(struct MHD_Connection *conn)
{
    struct track *t = track_of(conn);
    return t ? &t->note : NULL;
}

/* ------------------------------------------------------------------ */
/* the sweeper */

/* The deadline that t has missed at now, or -1. */
static int missed(const struct srv_guard *g, const struct track *t, double now)
{
    if (t->closing)
        return -1;
    if (t->state == T_HEADER && now > t->since + g->header_timeout)
        return L_HEADER;
    if (t->state == T_IDLE && now > t->since + g->idle_timeout + g->header_timeout)
        return L_HEADER;
    if (t->state == T_BODY && g->body_rate > 0 &&
        now > t->since + g->header_timeout + (double)t->body_bytes / g->body_rate)
        return L_BODY;
    return -1;
}

static void sweep(struct srv_guard *g)
{
    double now = srv_now();
    for (struct track *t = g->head; t; t = t->next) {
        int k = missed(g, t, now);
        if (k < 0)
            continue;
        /* libmicrohttpd sees the end of input and closes the connection. */
        if (t->fd >= 0)
            shutdown(t->fd, SHUT_RDWR);
        t->closing = true;
        hit(g, (enum limit_kind)k, t->ip ? t->ip->addr : NULL, t->ip ? t->ip->len : 0);
    }
    for (int k = 0; k < L_COUNT; k++)
        flush_line(g, (enum limit_kind)k, now);
}

static void *sweeper_main(void *arg)
{
    struct srv_guard *g = arg;
    pthread_mutex_lock(&g->mu);
    while (!g->stop) {
        struct timespec ts;
        clock_gettime(CLOCK_MONOTONIC, &ts);
        ts.tv_nsec += SWEEP_MS * 1000000L;
        ts.tv_sec += ts.tv_nsec / 1000000000L;
        ts.tv_nsec %= 1000000000L;
        pthread_cond_timedwait(&g->wake, &g->mu, &ts);
        if (!g->stop)
            sweep(g);
    }
    pthread_mutex_unlock(&g->mu);
    return NULL;
}

struct srv_guard *srv_guard_create(const struct srv_config *cfg, struct srv_metrics *m)
{
    struct srv_guard *g = calloc(1, sizeof *g);
    pthread_condattr_t ca;
    if (!g)
        return NULL;
    g->metrics = m;
    g->header_timeout = cfg->header_timeout;
    g->idle_timeout = cfg->idle_timeout;
    g->body_rate = (double)cfg->body_min_rate;
    g->max_connections = cfg->max_connections;
    g->max_per_ip = cfg->max_connections_per_ip;
    for (int k = 0; k < L_COUNT; k++)
        g->throttle[k].last = -1e9;
    pthread_mutex_init(&g->mu, NULL);
    pthread_condattr_init(&ca);
    pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
    pthread_cond_init(&g->wake, &ca);
    pthread_condattr_destroy(&ca);
    if (pthread_create(&g->sweeper, NULL, sweeper_main, g) != 0) {
        pthread_cond_destroy(&g->wake);
        pthread_mutex_destroy(&g->mu);
        free(g);
        return NULL;
    }
    return g;
}

void srv_guard_free(struct srv_guard *g)
{
    if (!g)
        return;
    pthread_mutex_lock(&g->mu);
    g->stop = true;
    pthread_cond_signal(&g->wake);
    pthread_mutex_unlock(&g->mu);
    pthread_join(g->sweeper, NULL);
    for (int b = 0; b < NBUCKETS; b++)
        while (g->buckets[b]) {
            struct ip_count *e = g->buckets[b];
            g->buckets[b] = e->next;
            free(e);
        }
    pthread_cond_destroy(&g->wake);
    pthread_mutex_destroy(&g->mu);
    free(g);
}
