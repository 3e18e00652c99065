/*
 * process_tuning.h -- process-wide memory settings the CLI and the daemon
 * apply first thing in main(). Linked into the binaries only: the core and
 * the codecs set no globals.
 */
#ifndef PLATFORM_PROCESS_TUNING_H
#define PLATFORM_PROCESS_TUNING_H

/* Asks glibc's malloc for transparent huge pages, one arena for all threads,
 * and keeps freed memory for reuse. The hugetlb tunable is read only when a process starts, so when it
 * is not set yet this sets GLIBC_TUNABLES and re-executes the program once
 * (same pid, same argv); if that fails it goes on with what mallopt() can
 * set. A GLIBC_TUNABLES that already names glibc.malloc.hugetlb is left as
 * the user set it. Call before any thread starts. */
void platform_tune_memory(char **argv);

#endif
