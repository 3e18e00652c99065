/*
 * config.h -- the daemon's settings, from flags and ANISOPARAM_* environment
 * variables (a flag wins over its variable, which wins over the default).
 * Every setting is one row of the table in config.c: flag, variable, field,
 * bounds, default and help; --help is generated from it.
 */
#ifndef SRV_CONFIG_H
#define SRV_CONFIG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

enum srv_log_format { SRV_LOG_TEXT = 0, SRV_LOG_JSON };

struct srv_config {
    char bind[64];       /* IPv4 or IPv6 literal */
    int port;            /* 0 = ephemeral */
    int workers;         /* solver threads */
    int queue;           /* pending-job limit */
    int http_threads;    /* libmicrohttpd polling threads */
    size_t max_body;     /* bytes */
    size_t max_memory;   /* bytes: bodies + estimated job peaks (server/memory_budget.h) */
    size_t max_response; /* bytes of an answer document */
    double memory_wait;  /* seconds a job waits for --max-memory before 503 */
    long max_vertices;   /* 0 = unlimited */
    int max_grid[2];     /* rows, columns */
    double job_timeout;  /* seconds from arrival to answer */
    double grace;        /* seconds to drain on SIGTERM */
    double idle_timeout; /* seconds an idle or stalled connection lives */
    /* Connection guards (server/conn_guard.h). */
    double header_timeout;      /* seconds for a whole request header */
    size_t body_min_rate;       /* bytes/s a body must keep after its grace; 0 = off */
    int max_connections;        /* open connections in all */
    int max_connections_per_ip; /* open connections from one address; 0 = no limit */
    int log_format;             /* enum srv_log_format */
};

enum srv_config_result { SRV_CONFIG_OK = 0, SRV_CONFIG_HELP, SRV_CONFIG_ERROR };

/* Every field from its row's default. */
void srv_config_defaults(struct srv_config *c);
/* Applies the environment, then argv. On SRV_CONFIG_ERROR, err names the bad
 * flag or variable and what was expected. */
enum srv_config_result srv_config_load(struct srv_config *c, int argc, char **argv, char *err,
                                       size_t errlen);
void srv_config_usage(FILE *f);

/* "256M", "1G", "4096", "64K" -> bytes. False on syntax or overflow. */
bool srv_parse_size(const char *s, size_t *out);

#endif
