/*
 * fd_limit.h -- raises the process's soft RLIMIT_NOFILE to its hard limit,
 * so the daemon can hold as many connections as the system lets it
 * (--max-connections defaults from the hard limit). Linked into the
 * binaries only.
 */
#ifndef PLATFORM_FD_LIMIT_H
#define PLATFORM_FD_LIMIT_H

/* Returns the soft limit in effect afterwards (-1 if it cannot be read). */
long platform_raise_fd_limit(void);

#endif
