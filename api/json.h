/*
 * json.h -- cJSON, with out of memory told apart from bad JSON. cJSON's
 * parser returns NULL for both; these wrappers install allocation hooks
 * that note a failed allocation on the calling thread, so a reader can
 * answer 503 out_of_memory instead of 400 malformed_json. Internal to api/.
 */
#ifndef API_JSON_H
#define API_JSON_H

#include <stdbool.h>
#include <stddef.h>

#include "api/error.h"

struct cJSON;
struct api_json_cut;

/* Parses text[0, len) as cJSON_ParseWithLengthOpts does, and refuses what
 * cJSON accepts but RFC 8259 does not make one document: content after the
 * value, and a member name twice in one object (malformed_json). On failure
 * sets err: out_of_memory, or bad_json_code with "<what> is not valid JSON
 * (near byte N)". cut: when text is the rest of api_json_cut(), the byte
 * offsets in messages are mapped back to the original text (else NULL). */
struct cJSON *api_json_parse(const char *text, size_t len, const struct api_json_cut *cut,
                             enum api_code bad_json_code, const char *what, struct api_error *err);

#endif
