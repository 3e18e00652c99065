/*
 * file_io.h -- the CLI's files: whole inputs in, whole outputs out. The
 * codecs in api/ work on bytes in memory; only the CLI touches files.
 */
#ifndef CLI_FILE_IO_H
#define CLI_FILE_IO_H

#include <stdbool.h>
#include <stddef.h>

#include "api/buf.h"
#include "api/error.h"

/* Reads a whole file (or stdin for "-") into a new NUL-terminated buffer
 * the caller frees; on failure nothing is allocated (file_unreadable, or
 * out_of_memory). */
bool cli_read_file(const char *path, char **data, size_t *len, struct api_error *err);
/* Writes b to path ("-" = stdout); file_unwritable on failure. */
bool cli_write_file(const char *path, const struct api_buf *b, struct api_error *err);

#endif
