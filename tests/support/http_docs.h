/*
 * http_docs.h -- what the HTTP tests that compare the daemon with the CLI
 * share: the example patch and a daemon started once, the result document
 * without its timing (which differs run to run), and the CLI's document for
 * the same request.
 */
#ifndef HTTP_DOCS_H
#define HTTP_DOCS_H

#include <stdbool.h>
#include <stddef.h>

#include "tests/support/http_client.h"

/* On the first call, reads examples/patch.obj into *obj and starts d with
 * no extra flags; later calls return the first call's outcome. */
bool http_example_setup(struct http_daemon *d, char **obj, size_t *obj_len);
/* json without its "timing_ms" member, printed again; NULL if not JSON. */
char *http_doc_without_timing(const char *json);
/* The document of `$BUILD/anisoparam ARGS --out-json TMP MESH`, without
 * its timing; NULL if the CLI failed. */
char *http_cli_document(const char *args, const char *mesh);

#endif
