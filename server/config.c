/*
 * config.c -- flags and environment variables of anisoparamd.
 *
 * Each setting is one row: flag, field, kind, bounds, default, help. The
 * variable is ANISOPARAM_ and the flag in capitals with '_' for '-'. The
 * defaults are parsed from the rows, the environment is applied next and
 * the command line last, so a flag wins. "auto" in a default (or a value)
 * asks the row's auto function.
 */
#include "server/config.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "server/memory_budget.h"

enum kind { K_TEXT, K_INT, K_LONG, K_SIZE, K_GRID, K_SECONDS, K_ENUM };

struct setting {
    const char *flag; /* without the leading "--" */
    size_t offset;    /* of the field in struct srv_config */
    enum kind kind;
    double lo, hi;              /* numeric bounds, inclusive */
    const char *const *choices; /* K_ENUM: names, NULL-terminated */
    long (*automatic)(void);    /* the value "auto" means, or NULL */
    const char *def, *metavar, *help;
};

static long online_cpus(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 && n < 1024 ? n : 1;
}

/* As many connections as file descriptors allow: the hard RLIMIT_NOFILE
 * (srv_http_start raises the soft limit to it), less a margin for the
 * daemon's own descriptors (listen socket, pipes, libraries). */
static long fd_limit_connections(void)
{
    struct rlimit rl;
    long margin = 128, cap = 1L << 20;
    if (getrlimit(RLIMIT_NOFILE, &rl) != 0)
        return 1024 - margin;
    long hard = rl.rlim_max == RLIM_INFINITY || rl.rlim_max > (rlim_t)cap ? cap : (long)rl.rlim_max;
    return hard - margin > 16 ? hard - margin : 16;
}

static const char *const log_formats[] = {"text", "json", NULL};

#define F(field) offsetof(struct srv_config, field)
static const struct setting settings[] = {
    {"bind", F(bind), K_TEXT, 0, 0, NULL, NULL, "127.0.0.1", "ADDR", "address to listen on"},
    {"port", F(port), K_INT, 0, 65535, NULL, NULL, "8080", "N", "TCP port, 0 = ephemeral"},
    {"workers", F(workers), K_INT, 1, 65536, NULL, online_cpus, "auto", "N",
     "solver threads (auto: the number of CPUs)"},
    {"queue", F(queue), K_INT, 1, 65536, NULL, NULL, "64", "N",
     "pending-job limit; a full queue answers 503"},
    {"max-body", F(max_body), K_SIZE, 1, (double)SIZE_MAX, NULL, NULL, "256M", "BYTES",
     "largest request body, K/M/G suffixes"},
    {"max-memory", F(max_memory), K_SIZE, 1 << 20, (double)SIZE_MAX, NULL, srv_memory_default_limit,
     "auto", "BYTES", "bodies plus estimated job peaks (auto: cgroup limit, else 75% of RAM)"},
    {"memory-wait", F(memory_wait), K_SECONDS, 0, 3600, NULL, NULL, "10", "S",
     "seconds a job that does not fit in --max-memory waits before 503"},
    {"max-response", F(max_response), K_SIZE, 1, (double)SIZE_MAX, NULL, NULL, "1G", "BYTES",
     "largest answer; a bigger grid is refused before solving"},
    {"max-vertices", F(max_vertices), K_LONG, 0, (double)LONG_MAX, NULL, NULL, "5000000", "N",
     "largest mesh, 0 = unlimited"},
    {"max-grid", F(max_grid), K_GRID, 0, INT_MAX, NULL, NULL, "4096x4096", "RxC",
     "largest remeshed grid"},
    {"job-timeout", F(job_timeout), K_SECONDS, 1e-3, 1e7, NULL, NULL, "300", "S",
     "seconds before a job answers 504"},
    {"grace", F(grace), K_SECONDS, 1e-3, 1e7, NULL, NULL, "30", "S",
     "seconds to drain jobs on SIGTERM"},
    {"http-threads", F(http_threads), K_INT, 1, 1024, NULL, NULL, "2", "N", "HTTP polling threads"},
    {"idle-timeout", F(idle_timeout), K_SECONDS, 1, 1e7, NULL, NULL, "60", "S",
     "seconds an idle or stalled connection lives"},
    {"header-timeout", F(header_timeout), K_SECONDS, 0.1, 1e7, NULL, NULL, "10", "S",
     "seconds for a whole request header, however it trickles (and a body's grace)"},
    {"body-min-rate", F(body_min_rate), K_SIZE, 0, (double)SIZE_MAX, NULL, NULL, "1K", "BYTES",
     "least bytes/s a body averages after its grace, 0 = off"},
    {"max-connections", F(max_connections), K_INT, 1, INT_MAX, NULL, fd_limit_connections, "auto",
     "N", "open connections (auto: the file-descriptor limit less 128)"},
    {"max-connections-per-ip", F(max_connections_per_ip), K_INT, 0, INT_MAX, NULL, NULL, "32", "N",
     "open connections from one address, 0 = no limit (use 0 behind a proxy)"},
    {"log-format", F(log_format), K_ENUM, 0, 0, log_formats, NULL, "text", "text|json",
     "request log format"},
};
#undef F
#define NSETTINGS (sizeof settings / sizeof settings[0])

bool srv_parse_size(const char *s, size_t *out)
{
    char *end;
    errno = 0;
    if (!s || !*s || *s == '-')
        return false;
    unsigned long long v = strtoull(s, &end, 10);
    if (errno || end == s)
        return false;
    const char *units = "KMG";
    const char *u = *end ? strchr(units, toupper((unsigned char)*end)) : NULL;
    unsigned shift = u ? 10u * (unsigned)(u - units + 1) : 0;
    end += u != NULL;
    end += *end == 'B' || *end == 'b';
    if (*end || (shift && v > (SIZE_MAX >> shift)))
        return false;
    *out = (size_t)(v << shift);
    return true;
}

static bool parse_long(const char *s, const struct setting *st, long *out)
{
    char *end;
    long v;
    if (st->automatic && !strcmp(s, "auto")) {
        v = st->automatic();
    } else {
        errno = 0;
        v = strtol(s, &end, 10);
        if (errno || end == s || *end)
            return false;
    }
    if (v < st->lo || v > st->hi)
        return false;
    *out = v;
    return true;
}

/* "RxC", or "N" for N x N. */
static bool parse_grid(const char *s, int rc[2])
{
    char *end;
    errno = 0;
    long r = strtol(s, &end, 10), c = r;
    if (errno || end == s || r < 0 || r > INT_MAX)
        return false;
    if (*end == 'x' || *end == 'X') {
        const char *q = end + 1;
        c = strtol(q, &end, 10);
        if (errno || end == q || c < 0 || c > INT_MAX)
            return false;
    }
    if (*end)
        return false;
    rc[0] = (int)r;
    rc[1] = (int)c;
    return true;
}

static bool parse_seconds(const char *s, const struct setting *st, double *out)
{
    char *end;
    errno = 0;
    double d = strtod(s, &end);
    if (errno || end == s || *end || !isfinite(d) || d < st->lo || d > st->hi)
        return false;
    *out = d;
    return true;
}

/* Parses value into row st's field of c; false when it does not parse. */
static bool set_field(struct srv_config *c, const struct setting *st, const char *value)
{
    char *field = (char *)c + st->offset;
    long l;
    switch (st->kind) {
    case K_TEXT:
        if (!*value || strlen(value) >= sizeof c->bind)
            return false;
        strcpy(field, value);
        return true;
    case K_INT:
        return parse_long(value, st, &l) && (*(int *)field = (int)l, true);
    case K_LONG:
        return parse_long(value, st, (long *)field);
    case K_SIZE:
        if (st->automatic && !strcmp(value, "auto"))
            return (*(size_t *)field = (size_t)st->automatic(), true);
        return srv_parse_size(value, (size_t *)field) && *(size_t *)field >= st->lo;
    case K_GRID:
        return parse_grid(value, (int *)field);
    case K_SECONDS:
        return parse_seconds(value, st, (double *)field);
    case K_ENUM:
        for (int i = 0; st->choices[i]; i++)
            if (!strcmp(value, st->choices[i]))
                return (*(int *)field = i, true);
        return false;
    }
    return false;
}

static bool apply(struct srv_config *c, const struct setting *st, const char *value,
                  const char *origin, char *err, size_t errlen)
{
    if (set_field(c, st, value))
        return true;
    snprintf(err, errlen, "%s: bad value '%s' (expected %s: %s)", origin, value, st->metavar,
             st->help);
    return false;
}

/* ANISOPARAM_ + the flag in capitals, '-' as '_'. */
static void env_name(const struct setting *st, char *out, size_t n)
{
    size_t k = (size_t)snprintf(out, n, "ANISOPARAM_");
    for (const char *p = st->flag; *p && k + 1 < n; p++)
        out[k++] = *p == '-' ? '_' : (char)toupper((unsigned char)*p);
    out[k] = '\0';
}

void srv_config_defaults(struct srv_config *c)
{
    memset(c, 0, sizeof *c);
    for (size_t i = 0; i < NSETTINGS; i++) {
        bool ok = set_field(c, &settings[i], settings[i].def);
        (void)ok; /* every default parses: checked by test_config */
    }
}

static const struct setting *find_flag(const char *name, size_t nlen)
{
    for (size_t i = 0; i < NSETTINGS; i++)
        if (strlen(settings[i].flag) == nlen && !strncmp(settings[i].flag, name, nlen))
            return &settings[i];
    return NULL;
}

/* One flag at argv[*a]; false with err. */
static bool one_flag(struct srv_config *c, int argc, char **argv, int *a, char *err, size_t errlen)
{
    const char *arg = argv[*a], *name = arg + 2, *eq = strchr(name, '=');
    const struct setting *st = find_flag(name, eq ? (size_t)(eq - name) : strlen(name));
    if (strncmp(arg, "--", 2) != 0 || !st) {
        snprintf(err, errlen, "%s '%s' (see --help)",
                 strncmp(arg, "--", 2) ? "unexpected argument" : "unknown option", arg);
        return false;
    }
    const char *value = eq ? eq + 1 : *a + 1 < argc ? argv[++*a] : NULL;
    if (!value) {
        snprintf(err, errlen, "--%s needs a value", st->flag);
        return false;
    }
    char origin[64];
    snprintf(origin, sizeof origin, "--%s", st->flag);
    return apply(c, st, value, origin, err, errlen);
}

enum srv_config_result srv_config_load(struct srv_config *c, int argc, char **argv, char *err,
                                       size_t errlen)
{
    for (size_t i = 0; i < NSETTINGS; i++) {
        char env[64];
        env_name(&settings[i], env, sizeof env);
        const char *v = getenv(env);
        if (v && *v && !apply(c, &settings[i], v, env, err, errlen))
            return SRV_CONFIG_ERROR;
    }
    for (int a = 1; a < argc; a++) {
        if (!strcmp(argv[a], "--help") || !strcmp(argv[a], "-h"))
            return SRV_CONFIG_HELP;
        if (!one_flag(c, argc, argv, &a, err, errlen))
            return SRV_CONFIG_ERROR;
    }
    return SRV_CONFIG_OK;
}

void srv_config_usage(FILE *f)
{
    fprintf(f, "usage: anisoparamd [options]\n"
               "HTTP service for anisoparam: POST /v1/parameterize, GET /livez /readyz /metrics\n"
               "/v1/version /v1/openapi.json. Each option can also be set by its environment\n"
               "variable; a flag wins.\n\n");
    for (size_t i = 0; i < NSETTINGS; i++) {
        char env[64], flag[48];
        env_name(&settings[i], env, sizeof env);
        snprintf(flag, sizeof flag, "--%s %s", settings[i].flag, settings[i].metavar);
        fprintf(f, "  %-22s %s (default %s)\n  %22s [%s]\n", flag, settings[i].help,
                settings[i].def, "", env);
    }
    fprintf(f, "  --help                 this text\n"
               "SIGTERM or SIGINT stops accepting, finishes running and queued jobs (up to\n"
               "--grace seconds), answers them and exits 0.\n");
}
