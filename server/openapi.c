/*
 * openapi.c -- embeds server/openapi.json with the assembler's .incbin, so
 * the document kept in the repository is exactly what GET /v1/openapi.json
 * serves, with no generated file and no read at run time. The path is
 * relative to the directory the compiler runs in (the repository root, as
 * make does). A NUL follows the bytes so the document is a C string. The
 * two symbols are hidden: nothing outside the binary sees them.
 */
#include "server/openapi.h"

__asm__(".pushsection .rodata\n"
        ".balign 16\n"
        ".globl srv_openapi_start_\n"
        ".hidden srv_openapi_start_\n"
        ".globl srv_openapi_end_\n"
        ".hidden srv_openapi_end_\n"
        "srv_openapi_start_:\n"
        ".incbin \"server/openapi.json\"\n"
        "srv_openapi_end_:\n"
        ".byte 0\n"
        ".popsection\n");

extern const char srv_openapi_start_[], srv_openapi_end_[];

const char *srv_openapi_json(size_t *len)
{
    *len = (size_t)(srv_openapi_end_ - srv_openapi_start_);
    return srv_openapi_start_;
}
