/*
 * log.h -- one line per request on stderr, as text or as JSON, and the few
 * lifecycle events of the daemon.
 */
#ifndef SRV_LOG_H
#define SRV_LOG_H

#include <stddef.h>

#include "server/config.h"

void srv_log_init(enum srv_log_format fmt);
/* nv < 0: no mesh was read. */
void srv_log_request(const char *method, const char *path, int status, size_t bytes, double ms,
                     long nv);
/* A lifecycle event ("draining", "stopped"); msg is plain words. */
void srv_log_event(const char *msg);

#endif
