/*
 * conn_guard.h -- what one client may hold of the daemon: connection caps
 * and read deadlines, whatever the trickle.
 *
 * libmicrohttpd's idle timeout restarts on every byte, so a client sending
 * one byte every few seconds keeps its connection forever (slowloris). The
 * guard tracks every connection from libmicrohttpd's connection callbacks
 * and a sweeper thread closes (shutdown(2)) those that miss a deadline:
 * - a request header must be complete within --header-timeout of the
 *   connection's start; on a kept-alive connection, within --header-timeout
 *   of its request line, which must come within --idle-timeout +
 *   --header-timeout of the previous answer (libmicrohttpd's idle timeout
 *   restarts on every byte of it);
 * - a body must then arrive at --body-min-rate on average after a grace of
 *   --header-timeout: by t_headers + timeout + bytes / rate.
 * A connection whose body is in (a job running, an answer going out) has no
 * deadline here (--job-timeout and --idle-timeout apply).
 * New connections over --max-connections, or over --max-connections-per-ip
 * from one address, are refused (closed at once). Every refusal and close
 * is counted in /metrics and logged, at most one line per second per kind.
 *
 * The guard also reads each request's raw URL (libmicrohttpd's URI log
 * callback) for the framing checks: its length, its query's argument
 * count, and escapes that decode to NUL or do not decode.
 */
#ifndef SRV_CONN_GUARD_H
#define SRV_CONN_GUARD_H

#include <microhttpd.h>
#include <stdbool.h>
#include <stddef.h>
#include <sys/socket.h>

#include "server/config.h"
#include "server/metrics.h"

/* The most query arguments a request may have; libmicrohttpd is kept from
 * parsing more (each costs it a record in the connection's memory, and
 * past that memory it drops the connection without an answer). */
#define SRV_MAX_QUERY_ARGS 256

/* What the raw URL of the current request showed. */
struct srv_uri_note {
    size_t length;   /* bytes of the URL, query included */
    int query_args;  /* arguments in the query, as sent */
    bool bad_escape; /* a '%' not followed by two hex digits */
    bool nul;        /* %00 or a control byte; in the path, an escaped control byte */
};

struct srv_guard;

/* Starts the sweeper. NULL on failure (no memory, no thread). */
struct srv_guard *srv_guard_create(const struct srv_config *cfg, struct srv_metrics *m);
/* Stops the sweeper; call after MHD_stop_daemon (every connection closed). */
void srv_guard_free(struct srv_guard *g);
int srv_guard_connections(struct srv_guard *g);

/* libmicrohttpd callbacks, cls = the guard: MHD_OPTION_ACCEPT_POLICY_CALLBACK,
 * MHD_OPTION_NOTIFY_CONNECTION and MHD_OPTION_URI_LOG_CALLBACK. */
enum MHD_Result srv_guard_accept(void *cls, const struct sockaddr *addr, socklen_t addrlen);
void srv_guard_notify(void *cls, struct MHD_Connection *conn, void **socket_context,
                      enum MHD_ConnectionNotificationCode code);
void *srv_guard_uri(void *cls, const char *uri, struct MHD_Connection *conn);

/* A request's life, from the access handler: its header is in (the body
 * clock starts); n more body bytes arrived; the body is complete or will
 * not be read (no deadline until the request completes); the request
 * completed (the connection waits for its next request line). */
void srv_guard_headers_in(struct MHD_Connection *conn);
void srv_guard_body_bytes(struct MHD_Connection *conn, size_t n);
void srv_guard_body_done(struct MHD_Connection *conn);
void srv_guard_request_done(struct MHD_Connection *conn);
/* The current request's URL note; NULL for an untracked connection. */
const struct srv_uri_note *srv_guard_uri_note(struct MHD_Connection *conn);

#endif
