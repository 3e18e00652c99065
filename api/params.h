/*
 * params.h -- the one table of request parameters (api/param_table.h) and
 * everything derived from it: lookup by name, parsing from text (CLI, query
 * string, multipart fields) and from JSON, the "expected ..." messages, the
 * CLI's help and the OpenAPI schemas.
 *
 * A parameter is one row: its name (snake_case; the CLI spells it --name
 * with dashes), a type, bounds, a default, a help line and the interfaces
 * that take it. Values are kept per row (struct api_value) in the request;
 * the code that uses a parameter reads it by id (API_P_BETA, ...). Adding a
 * parameter is one row plus the code that reads it.
 */
#ifndef API_PARAMS_H
#define API_PARAMS_H

#include <stdbool.h>
#include <stddef.h>

#include "api/buf.h"
#include "api/error.h"

/* Where a parameter is accepted. */
enum {
    API_IN_CLI = 1,   /* --name VALUE on the command line */
    API_IN_QUERY = 2, /* ?name=VALUE */
    API_IN_FORM = 4,  /* a multipart field (or part) named name */
    API_IN_JSON = 8,  /* a member of the JSON request document */
    API_IN_HTTP = API_IN_QUERY | API_IN_FORM | API_IN_JSON,
    API_IN_ALL = API_IN_CLI | API_IN_HTTP,
};

enum api_param_type {
    API_T_ENUM,    /* one of .choices; JSON: a string */
    API_T_NUMBER,  /* a finite double within the bounds; JSON: a number */
    API_T_INT,     /* an integer within the bounds; JSON: a number */
    API_T_VEC3,    /* three finite numbers "x,y,z", not all zero; JSON: [x, y, z] or text */
    API_T_BOOL,    /* 1, true, 0, false (empty text = true); JSON: true/false */
    API_T_GRID,    /* RxC, R and C >= .lo; JSON: [R, C] or "RxC" */
    API_T_IDS4,    /* four non-negative ids "a,b,c,d"; JSON: [a, b, c, d] or text */
    API_T_TEXT,    /* any text (a file path on the CLI, a part's bytes over HTTP) */
    API_T_FIELD,   /* a field generator "NAME[:ARGS]" (api/field_spec.h); JSON: the text or
                      {"generator": NAME, ...} */
    API_T_SMOOTH,  /* a boolean; JSON: true/false or {"weight": W}, W > 0 (num; NaN if none) */
    API_T_BETA,    /* a number within the bounds (num), a list "b1,b2,..." of at most
                      API_SWEEP_MAX (list, nlist), or "auto" (flag); JSON: a number, an
                      array of numbers or "auto" */
    API_T_MESH,    /* data: the mesh (JSON: an object; a part; the CLI's operand) */
    API_T_OBJ,     /* data: OBJ text in a JSON string */
    API_T_VECTORS, /* data: one [x, y, z] per face (JSON array, or text lines) */
};

struct api_param {
    const char *name;
    const char *alias; /* a second name the HTTP forms accept, or NULL */
    enum api_param_type type;
    unsigned where;             /* API_IN_* */
    double lo, hi;              /* API_T_NUMBER, API_T_GRID: bounds */
    bool lo_open, hi_open;      /* exclusive bounds */
    const char *const *choices; /* API_T_ENUM: NULL-terminated names */
    const char *def;            /* the default as text, NULL = none */
    const char *metavar;        /* the CLI's placeholder ("B", "RxC", "FILE") */
    const char *help;           /* one line */
};

enum api_param_id {
#define API_PARAM(id, ...) API_P_##id,
#include "api/param_table.h"
#undef API_PARAM
    API_P_COUNT
};

extern const struct api_param api_params[API_P_COUNT];

/* A parsed value. Text is owned (freed by api_values_free). */
struct api_value {
    bool set;
    double num;    /* NUMBER */
    int index;     /* ENUM: position in choices */
    bool flag;     /* BOOL */
    int ids[4];    /* GRID: ids[0] x ids[1]; IDS4 */
    double vec[3]; /* VEC3 */
    double *list;  /* BETA: a sweep's values (owned), nlist of them; NULL otherwise */
    int nlist;
    char *text; /* TEXT, and the raw text of data parameters */
    size_t len; /* of text */
};

/* The most values a β sweep takes (each is a solve). */
#define API_SWEEP_MAX 32

/* The row named name (or its alias, on the HTTP forms) that interface
 * `where` accepts, or -1. The CLI's dashed spelling is accepted everywhere
 * but in JSON members. */
int api_param_find(const char *name, size_t len, unsigned where);

/* Parses text as row id's type into *v (v unchanged on failure); the error
 * names the parameter and what was expected. */
bool api_param_parse_text(int id, const char *text, struct api_value *v, struct api_error *err);
struct cJSON;
bool api_param_parse_json(int id, const struct cJSON *j, struct api_value *v,
                          struct api_error *err);

/* What row id expects, in words: "a finite number >= 0", "one of a, b or
 * c", "RxC with R, C >= 2 (rows x columns)". Used by the messages and help. */
void api_param_describe(int id, struct api_buf *out);

/* "unknown parameter "x" (expected a, b or c)" over the rows of `where`; the
 * name is echoed as printable ASCII only. Returns false. */
bool api_param_unknown(const char *name, unsigned where, struct api_error *err);

/* The CLI's option list, one block per row of API_IN_CLI. */
void api_params_cli_help(struct api_buf *out);
/* JSON schema of row id's value as interface `where` takes it (OpenAPI 3.1 /
 * JSON Schema 2020-12), with its bounds, default and description. */
void api_param_schema_json(int id, unsigned where, struct api_buf *out);

/* The regular expression (anchored; ECMA-262 and POSIX ERE alike) of the
 * text forms of a GRID or IDS4 row: exactly the texts that parse. Nothing
 * for the other types. */
void api_param_pattern(int id, struct api_buf *out);

/* The OpenAPI pieces: the query parameter objects of POST /v1/parameterize
 * (a JSON array; an alias is a parameter of its own), and the "properties"
 * object of the JSON document (API_IN_JSON) or of the multipart form
 * (API_IN_FORM), in which an alias is {"$ref": self + name} (self: the
 * JSON pointer of that properties object, ending in '/'). */
void api_params_query_parameters(struct api_buf *out);
void api_params_object_properties(unsigned where, const char *self, struct api_buf *out);
/* The JSON document takes a row by its name or its alias, not both: one
 * {"not": {"required": [name, alias]}} per row with an alias (a JSON array,
 * possibly empty). */
void api_params_one_name_each(struct api_buf *out);

/* The values of every row, with the defaults parsed in. */
void api_values_init(struct api_value v[API_P_COUNT]);
void api_values_free(struct api_value v[API_P_COUNT]);

#endif
