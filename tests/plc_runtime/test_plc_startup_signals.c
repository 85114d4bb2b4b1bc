/* test_plc_startup_signals.c -- the exit contract from the first instruction: SIGTERM at
 * random instants of `plc run`'s start-up (the shipped table: the twin, the console, every
 * init) ends the run as its limit would (status 0, the profile printed), and a reader gone
 * before the first line (`plc run | head -1`, `plc demo tour | head -1`) is status 0, never
 * 143 or 141 (the handlers used to be installed after init). */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "tests/support/cli_run.h"

static char plc[512], dir[256], outfile[300];

static int setup(void **state)
{
    (void)state;
    if (cli_binary("plc", plc, sizeof plc) != 0)
        return -1;
    snprintf(dir, sizeof dir, "/tmp/plc_startsig.%ld", (long)getpid());
    mkdir(dir, 0700);
    char sock[300];
    snprintf(sock, sizeof sock, "%s/console.sock", dir);
    setenv("PLC_CONSOLE_SOCKET", sock, 1); /* the shipped table's console: a private path */
    snprintf(outfile, sizeof outfile, "%s/out.txt", dir);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd) == 0 ? 0 : -1;
}

/* plc with args (NULL-terminated), stdout to fd_out, stderr to /dev/null; fd_close (the
 * pipe's read end, or -1) closed in the child, so that the test is the only reader. */
static pid_t spawn(char *const args[], int fd_out, int fd_close)
{
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        int null = open("/dev/null", O_WRONLY);
        if (fd_close >= 0)
            close(fd_close);
        signal(SIGPIPE, SIG_DFL); /* as a shell's pipeline starts it (ignored is inherited) */
        signal(SIGTERM, SIG_DFL);
        dup2(fd_out, 1);
        dup2(null, 2);
        execv(plc, args);
        _exit(127);
    }
    return pid;
}

static int status_of(pid_t pid)
{
    int st;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

/* Wall time [us] of the least a start costs before main's first instruction and after it:
 * `plc programs` (exec, the dynamic loader, a sanitizer's runtime, the registrations, exit),
 * the fastest of 3. A signal before main cannot meet a handler; the instants begin here. */
static long exec_us(void)
{
    char *args[] = {plc, "programs", NULL};
    long best = -1;
    for (int k = 0; k < 3; k++) {
        struct timespec t0, t1;
        int null = open("/dev/null", O_WRONLY);
        clock_gettime(CLOCK_MONOTONIC, &t0);
        pid_t pid = spawn(args, null, -1);
        close(null);
        assert_int_equal(status_of(pid), 0);
        clock_gettime(CLOCK_MONOTONIC, &t1);
        long us = (t1.tv_sec - t0.tv_sec) * 1000000L + (t1.tv_nsec - t0.tv_nsec) / 1000;
        if (best < 0 || us < best)
            best = us;
    }
    return best;
}

/* SIGTERM at random instants of the start-up: from the time a start costs before the table
 * is read (exec_us) to 40 ms after it (the init of the shipped table: ~10 ms, where the
 * handlers used to be missing), 12 times: each run ends with status 0 and prints its profile
 * (the exit path of a limit). */
static void test_sigterm_during_start_up(void **state)
{
    (void)state;
    char *args[] = {plc, "run", "--emulate", "x20cp1486", "--duration", "30", "--quiet", NULL};
    long t_exec = exec_us();
    srand((unsigned)time(NULL));
    for (int k = 0; k < 12; k++) {
        int fd = open(outfile, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        assert_true(fd >= 0);
        pid_t pid = spawn(args, fd, -1);
        close(fd);
        long us = t_exec + rand() % 40000;
        nanosleep(&(struct timespec){0, us * 1000L}, NULL);
        kill(pid, SIGTERM);
        int rc = status_of(pid);
        char text[1 << 14] = "";
        FILE *f = fopen(outfile, "r");
        assert_non_null(f);
        size_t n = fread(text, 1, sizeof text - 1, f);
        text[n] = '\0';
        fclose(f);
        if (rc != 0 || !strstr(text, "cycle-time violations: 0"))
            fail_msg("SIGTERM %ld us after the start: status %d, printed:\n%.500s", us, rc, text);
    }
}

/* The reader of stdout gone before the first line: status 0 for `plc run` (SIGPIPE ends the
 * run as documented) and `plc demo tour` (its output fails with EPIPE, the demo ends). */
static void test_reader_gone_at_start(void **state)
{
    (void)state;
    char *run[] = {plc, "run", "--emulate", "x20cp1486", "--duration", "2", NULL};
    char *demo[] = {plc, "demo", "tour", NULL};
    char *const *cmds[] = {run, demo};
    for (int c = 0; c < 2; c++)
        for (int k = 0; k < 3; k++) {
            int p[2];
            assert_int_equal(pipe(p), 0);
            pid_t pid = spawn((char *const *)cmds[c], p[1], p[0]);
            close(p[1]);
            char line[256];
            FILE *f = fdopen(p[0], "r");
            assert_non_null(f);
            if (k > 0) /* k = 0: closed before anything is read */
                (void)fgets(line, sizeof line, f);
            fclose(f);
            int rc = status_of(pid);
            if (rc != 0)
                fail_msg("plc %s with its reader gone (try %d): status %d", cmds[c][1], k, rc);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sigterm_during_start_up),
        cmocka_unit_test(test_reader_gone_at_start),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
