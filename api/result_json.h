/*
 * result_json.h -- the result document (README "The result document"),
 * identical for the CLI and the daemon.
 */
#ifndef API_RESULT_JSON_H
#define API_RESULT_JSON_H

#include <stdbool.h>

#include "api/buf.h"
#include "core/ap.h"

void api_result_json(const struct ap_result *res, bool per_vertex, struct api_buf *out);

#endif
