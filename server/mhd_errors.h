/*
 * mhd_errors.h -- libmicrohttpd's own error answers become problem
 * documents (mhd_errors.c explains how); this only says where to count them.
 */
#ifndef SRV_MHD_ERRORS_H
#define SRV_MHD_ERRORS_H

#include "server/metrics.h"

/* Counts each such answer in m under route "other" (NULL: not counted).
 * Set before the daemon starts. */
void srv_mhd_errors_count_in(struct srv_metrics *m);

#endif
