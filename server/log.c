/*
 * log.c -- request and event lines on stderr. Each line is written with a
 * single fputs on a line-buffered stderr so lines from several threads never
 * interleave (stdio locks the stream per call).
 */
#include "server/log.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

#include "api/buf.h"

static enum srv_log_format log_format;

void srv_log_init(enum srv_log_format fmt)
{
    log_format = fmt;
}

static void timestamp(char *out, size_t n)
{
    struct timespec ts;
    struct tm tm;
    clock_gettime(CLOCK_REALTIME, &ts);
    gmtime_r(&ts.tv_sec, &tm);
    size_t k = strftime(out, n, "%Y-%m-%dT%H:%M:%S", &tm);
    snprintf(out + k, n - k, ".%03ldZ", ts.tv_nsec / 1000000);
}

/* Text form: control bytes and spaces in a path would break the line's
 * fields, so they print as %XX. */
static void text_escaped(struct api_buf *b, const char *s)
{
    for (; *s; s++) {
        unsigned char ch = (unsigned char)*s;
        if (ch <= 0x20 || ch == 0x7f)
            api_buf_printf(b, "%%%02X", ch);
        else
            api_buf_append(b, s, 1);
    }
}

static void emit(struct api_buf *b)
{
    api_buf_puts(b, "\n");
    if (!b->failed)
        fputs(b->data, stderr);
    api_buf_free(b);
}

void srv_log_request(const char *method, const char *path, int status, size_t bytes, double ms,
                     long nv)
{
    char ts[40];
    struct api_buf b;
    timestamp(ts, sizeof ts);
    api_buf_init(&b);
    if (log_format == SRV_LOG_JSON) {
        api_buf_printf(&b, "{\"time\":\"%s\",\"method\":", ts);
        api_buf_json_string(&b, method);
        api_buf_puts(&b, ",\"path\":");
        api_buf_json_string(&b, path);
        api_buf_printf(&b, ",\"status\":%d,\"bytes\":%zu,\"ms\":%.3f", status, bytes, ms);
        if (nv >= 0)
            api_buf_printf(&b, ",\"vertices\":%ld", nv);
        api_buf_puts(&b, "}");
    } else {
        api_buf_printf(&b, "%s ", ts);
        text_escaped(&b, method);
        api_buf_puts(&b, " ");
        text_escaped(&b, path);
        api_buf_printf(&b, " %d %zu %.3fms", status, bytes, ms);
        if (nv >= 0)
            api_buf_printf(&b, " vertices=%ld", nv);
        else
            api_buf_puts(&b, " vertices=-");
    }
    emit(&b);
}

void srv_log_event(const char *msg)
{
    char ts[40];
    struct api_buf b;
    timestamp(ts, sizeof ts);
    api_buf_init(&b);
    if (log_format == SRV_LOG_JSON) {
        api_buf_printf(&b, "{\"time\":\"%s\",\"event\":", ts);
        api_buf_json_string(&b, msg);
        api_buf_puts(&b, "}");
    } else {
        api_buf_printf(&b, "%s anisoparamd: %s", ts, msg);
    }
    emit(&b);
}
