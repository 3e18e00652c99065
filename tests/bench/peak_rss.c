/*
 * peak_rss.c -- runs a command and reports its wall time and peak memory.
 *
 *   peak_rss REPORT CMD [ARGS...]
 *
 * The child's stdout and stderr pass through. REPORT gets one line,
 * "wall_ms=W cpu_ms=C rss_kb=R status=S": W the wall time from fork to the
 * child's exit (monotonic clock), C its user + system CPU time, R its peak
 * resident set (ru_maxrss), both from wait4, S its exit status (128+signal if
 * killed). peak_rss exits with S. CPU time says less about the wall time than
 * one would like, but it is far less disturbed by other load on the machine.
 */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* wait4 is a BSD/GNU call glibc hides under plain _POSIX_C_SOURCE. */
pid_t wait4(pid_t pid, int *status, int options, struct rusage *ru);

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: peak_rss REPORT CMD [ARGS...]\n");
        return 2;
    }
    double t0 = now_ms();
    pid_t pid = fork();
    if (pid < 0) {
        perror("fork");
        return 2;
    }
    if (pid == 0) {
        execvp(argv[2], argv + 2);
        fprintf(stderr, "peak_rss: cannot run %s: %s\n", argv[2], strerror(errno));
        _exit(127);
    }
    int st = 0;
    struct rusage ru;
    memset(&ru, 0, sizeof ru);
    while (wait4(pid, &st, 0, &ru) < 0) {
        if (errno != EINTR) {
            perror("wait4");
            return 2;
        }
    }
    double wall = now_ms() - t0;
    int code = WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? 128 + WTERMSIG(st) : 255;
    FILE *fp = fopen(argv[1], "w");
    if (!fp) {
        perror(argv[1]);
        return 2;
    }
    double cpu = (double)(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 +
                 (double)(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e3;
    fprintf(fp, "wall_ms=%.3f cpu_ms=%.3f rss_kb=%ld status=%d\n", wall, cpu, (long)ru.ru_maxrss,
            code);
    if (fclose(fp) != 0)
        return 2;
    return code;
}
