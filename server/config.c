/*
 * config.c -- flags and environment variables of anisoparamd.
 *
 * Each setting is one row of a table: flag, variable, parser. The
 * environment is applied first and the command line second, so a flag wins.
 */
#include "server/config.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum kind { K_BIND, K_INT, K_SIZE, K_LONG, K_GRID, K_SECONDS, K_LOGFMT };

struct setting {
    const char *flag; /* without the leading "--" */
    const char *env;  /* NULL: flag only */
    enum kind kind;
    const char *help;
};

static const struct setting settings[] = {
    {"bind", "ANISOPARAM_BIND", K_BIND, "ADDR     address to listen on (default 127.0.0.1)"},
    {"port", "ANISOPARAM_PORT", K_INT, "N        TCP port, 0 = ephemeral (default 8080)"},
    {"workers", "ANISOPARAM_WORKERS", K_INT, "N     solver threads (default: number of CPUs)"},
    {"queue", "ANISOPARAM_QUEUE", K_INT,
     "N       pending-job limit; a full queue answers 503 "
     "(default 64)"},
    {"max-body", "ANISOPARAM_MAX_BODY", K_SIZE,
     "BYTES largest request body, K/M/G suffixes "
     "(default 256M)"},
    {"max-vertices", "ANISOPARAM_MAX_VERTICES", K_LONG, "N largest mesh (default 5000000)"},
    {"max-grid", "ANISOPARAM_MAX_GRID", K_GRID, "RxC  largest remeshed grid (default 4096x4096)"},
    {"job-timeout", "ANISOPARAM_JOB_TIMEOUT", K_SECONDS,
     "S seconds before a job answers 504 "
     "(default 300)"},
    {"grace", "ANISOPARAM_GRACE", K_SECONDS,
     "S       seconds to drain jobs on SIGTERM "
     "(default 30)"},
    {"http-threads", "ANISOPARAM_HTTP_THREADS", K_INT, "N HTTP polling threads (default 2)"},
    {"idle-timeout", "ANISOPARAM_IDLE_TIMEOUT", K_SECONDS,
     "S seconds an idle or stalled "
     "connection lives (default 60)"},
    {"log-format", "ANISOPARAM_LOG_FORMAT", K_LOGFMT,
     "text|json  request log format "
     "(default text)"},
};
#define NSETTINGS (sizeof settings / sizeof settings[0])

void srv_config_defaults(struct srv_config *c)
{
    memset(c, 0, sizeof *c);
    strcpy(c->bind, "127.0.0.1");
    c->port = 8080;
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    c->workers = n > 0 && n < 1024 ? (int)n : 1;
    c->queue = 64;
    c->http_threads = 2;
    c->max_body = (size_t)256 << 20;
    c->max_vertices = 5000000;
    c->max_grid_rows = c->max_grid_cols = 4096;
    c->job_timeout = 300;
    c->grace = 30;
    c->idle_timeout = 60;
    c->log_format = SRV_LOG_TEXT;
}

bool srv_parse_size(const char *s, size_t *out)
{
    char *end;
    errno = 0;
    if (!s || !*s || *s == '-')
        return false;
    unsigned long long v = strtoull(s, &end, 10);
    if (errno || end == s)
        return false;
    unsigned shift = 0;
    switch (*end) {
    case 'k':
    case 'K':
        shift = 10;
        end++;
        break;
    case 'm':
    case 'M':
        shift = 20;
        end++;
        break;
    case 'g':
    case 'G':
        shift = 30;
        end++;
        break;
    default:
        break;
    }
    if (*end == 'B' || *end == 'b')
        end++;
    if (*end)
        return false;
    if (shift && v > (SIZE_MAX >> shift))
        return false;
    *out = (size_t)(v << shift);
    return true;
}

static bool parse_long(const char *s, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < lo || v > hi)
        return false;
    *out = v;
    return true;
}

static bool parse_grid(const char *s, int *rows, int *cols)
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
    *rows = (int)r;
    *cols = (int)c;
    return true;
}

/* Applies one value; false with err set when it does not parse. */
static bool apply(struct srv_config *c, const struct setting *st, const char *value,
                  const char *origin, char *err, size_t errlen)
{
    long l;
    size_t z;
    double d;
    char *end;
    switch (st->kind) {
    case K_BIND:
        if (strlen(value) == 0 || strlen(value) >= sizeof c->bind)
            break;
        strcpy(c->bind, value);
        return true;
    case K_INT:
        if (!strcmp(st->flag, "port")) {
            if (!parse_long(value, 0, 65535, &l))
                break;
            c->port = (int)l;
        } else {
            if (!parse_long(value, 1, 4096 * 16, &l))
                break;
            if (!strcmp(st->flag, "workers"))
                c->workers = (int)l;
            else if (!strcmp(st->flag, "queue"))
                c->queue = (int)l;
            else
                c->http_threads = (int)l;
        }
        return true;
    case K_SIZE:
        if (!srv_parse_size(value, &z) || z == 0)
            break;
        c->max_body = z;
        return true;
    case K_LONG:
        if (!parse_long(value, 0, LONG_MAX, &l))
            break;
        c->max_vertices = l;
        return true;
    case K_GRID:
        if (!parse_grid(value, &c->max_grid_rows, &c->max_grid_cols))
            break;
        return true;
    case K_SECONDS:
        errno = 0;
        d = strtod(value, &end);
        if (errno || end == value || *end || !isfinite(d) || d <= 0 || d > 1e7)
            break;
        if (!strcmp(st->flag, "job-timeout"))
            c->job_timeout = d;
        else if (!strcmp(st->flag, "grace"))
            c->grace = d;
        else
            c->idle_timeout = d;
        return true;
    case K_LOGFMT:
        if (!strcmp(value, "text"))
            c->log_format = SRV_LOG_TEXT;
        else if (!strcmp(value, "json"))
            c->log_format = SRV_LOG_JSON;
        else
            break;
        return true;
    }
    snprintf(err, errlen, "%s: bad value '%s' (expected %s)", origin, value, st->help);
    return false;
}

enum srv_config_result srv_config_load(struct srv_config *c, int argc, char **argv, char *err,
                                       size_t errlen)
{
    for (size_t i = 0; i < NSETTINGS; i++) {
        const char *v = getenv(settings[i].env);
        if (v && *v && !apply(c, &settings[i], v, settings[i].env, err, errlen))
            return SRV_CONFIG_ERROR;
    }
    for (int a = 1; a < argc; a++) {
        const char *arg = argv[a];
        if (!strcmp(arg, "--help") || !strcmp(arg, "-h"))
            return SRV_CONFIG_HELP;
        if (strncmp(arg, "--", 2) != 0) {
            snprintf(err, errlen, "unexpected argument '%s' (see --help)", arg);
            return SRV_CONFIG_ERROR;
        }
        const char *name = arg + 2, *eq = strchr(name, '=');
        size_t nlen = eq ? (size_t)(eq - name) : strlen(name);
        const struct setting *st = NULL;
        for (size_t i = 0; i < NSETTINGS; i++)
            if (strlen(settings[i].flag) == nlen && !strncmp(settings[i].flag, name, nlen))
                st = &settings[i];
        if (!st) {
            snprintf(err, errlen, "unknown option '%s' (see --help)", arg);
            return SRV_CONFIG_ERROR;
        }
        const char *value = eq ? eq + 1 : NULL;
        if (!value) {
            if (a + 1 >= argc) {
                snprintf(err, errlen, "--%s needs a value", st->flag);
                return SRV_CONFIG_ERROR;
            }
            value = argv[++a];
        }
        char origin[64];
        snprintf(origin, sizeof origin, "--%s", st->flag);
        if (!apply(c, st, value, origin, err, errlen))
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
    for (size_t i = 0; i < NSETTINGS; i++)
        fprintf(f, "  --%s %s\n      [%s]\n", settings[i].flag, settings[i].help, settings[i].env);
    fprintf(f, "  --help              this text\n"
               "SIGTERM or SIGINT stops accepting, finishes running and queued jobs (up to\n"
               "--grace seconds), answers them and exits 0.\n");
}
