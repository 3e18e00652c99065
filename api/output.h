/*
 * output.h -- the one table of output formats: what can be answered (the
 * document, the input mesh with its UVs, the remeshed grid), in which media
 * type, from which CLI option, and the function that renders it. The
 * daemon negotiates a row from ?output= and Accept; the CLI renders one row
 * per output option given.
 */
#ifndef API_OUTPUT_H
#define API_OUTPUT_H

#include <stdbool.h>

#include "api/buf.h"
#include "api/error.h"
#include "api/pipeline.h"

struct api_output_format {
    const char *what;       /* the ?output= value that selects it */
    const char *media_type; /* Content-Type of the answer */
    int cli_param;          /* the CLI option writing it (API_P_OUT_*) */
    /* Whether the request can be answered so, before anything is solved
     * (NULL: always); false with err (400). */
    bool (*check)(const struct api_request *r, struct api_error *err);
    /* Appends the answer to out; false with err (out of memory, or what the
     * format cannot draw). */
    bool (*render)(const struct api_request *r, const struct api_solution *s, struct api_buf *out,
                   struct api_error *err);
};

enum { API_FORMAT_DOCUMENT = 0 }; /* the first row: the result document */
extern const struct api_output_format api_output_formats[];
extern const int api_output_format_count;

/* The choices of the output parameter, NULL-terminated ("obj" is "mesh";
 * "picture" answers image/svg+xml or image/png by Accept). */
extern const char *const api_output_names[];

/* The choices of the format parameter (a media type by its short name:
 * json, obj, ply, svg, png, text), NULL-terminated. */
extern const char *const api_format_names[];

/* The row to answer with: output and format are the indexes of the output
 * and format parameters' choices (-1 when not given), accept the Accept
 * header (NULL: anything; ignored when format is given). -1 with err (406
 * not_acceptable) when nothing fits. */
int api_output_negotiate(int output, int format, const char *accept, struct api_error *err);

/* Whether request r can be answered with row `format` (the grid needs the
 * grid parameter, a picture what it draws); false with err (400
 * bad_parameter) when not. */
bool api_output_check(int format, const struct api_request *r, struct api_error *err);

/* Renders row `format` of s into out; false (out of memory) with err set. */
bool api_render(int format, const struct api_request *r, const struct api_solution *s,
                struct api_buf *out, struct api_error *err);

#endif
