/*
 * args.h -- the command line, read against the parameter table: every row
 * that the CLI takes is an option --name-with-dashes, its help line comes
 * from the row, and its value is checked by the row's type.
 */
#ifndef CLI_ARGS_H
#define CLI_ARGS_H

#include "api/request.h"

/* Parses argv into r and the MESH operand into *mesh. Returns -1 to go on,
 * or the exit status: 0 after --help or --version, 2 on a usage error (with
 * one line on stderr). */
int cli_parse_args(int argc, char **argv, struct api_request *r, const char **mesh);

#endif
