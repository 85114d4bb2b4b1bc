/* test_experiment_cli.c -- `plc experiment` as the engineer runs it: one JSON object with the
 * same keys in "measured" and "true", exit 0; a bad NAME, option or file exits 1 with a
 * message naming what was wrong. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "tests/support/cli_run.h"

static char plc[512];
static char bad_plant[512];
static char out[1 << 14];

static int run(const char *args)
{
    char cmd[1024];
    assert_true(snprintf(cmd, sizeof cmd, "experiment %s", args) < (int)sizeof cmd);
    return cli_run(plc, cmd, out, sizeof out);
}

static void expect_out(const char *text)
{
    cli_expect(out, text);
}

static int setup(void **state)
{
    (void)state;
    const char *build = getenv("BUILD");
    snprintf(plc, sizeof plc, "%s/bin/plc", build ? build : "build");
    snprintf(bad_plant, sizeof bad_plant, "%s/tests/experiments/bad_plant.params",
             build ? build : "build");
    return access(plc, X_OK) == 0 ? 0 : -1;
}

/* The JSON shape: the experiment's name, then measured and true with the same keys in the
 * same order (the kt3 plant: the factor 3 in both). */
static void test_json(void **state)
{
    (void)state;
    assert_int_equal(run("torque-constant --plant twin/examples/plant-kt3.params"), 0);
    expect_out("{\"experiment\": \"torque-constant\", \"measured\": {\"torque_constant_factor\": 3");
    expect_out("\"true\": {\"torque_constant_factor\": 3, \"torque_constant\": 1.8, ");
    expect_out("\"figures\": {");
    char *m = strstr(out, "\"measured\": {"), *t = strstr(out, "\"true\": {");
    assert_non_null(m);
    assert_non_null(t);
    /* Same keys: strip the numbers of both objects and compare. */
    char km[512] = "", kt[512] = "";
    for (char *p = m + 13, *k = km; *p && *p != '}'; p++)
        if (*p == '"' || (*p >= 'a' && *p <= 'z') || *p == '_')
            *k++ = *p;
    for (char *p = t + 9, *k = kt; *p && *p != '}'; p++)
        if (*p == '"' || (*p >= 'a' && *p <= 'z') || *p == '_')
            *k++ = *p;
    assert_string_equal(km, kt);
}

static void test_refusals(void **state)
{
    (void)state;
    assert_int_equal(run("no-such"), 1);
    expect_out("unknown experiment 'no-such'");
    expect_out("torque-constant, coulomb");
    assert_int_equal(run(""), 1);
    expect_out("usage: plc experiment NAME");
    assert_int_equal(run("coulomb --plant /nonexistent/plant.params"), 1);
    expect_out("plant: ");
    expect_out("/nonexistent/plant.params");
    assert_int_equal(run("coulomb --drive /nonexistent/acopos.params"), 1);
    expect_out("drive table: ");
    /* A plant file the reader refuses: file, line, key and reason, nothing run. */
    FILE *f = fopen(bad_plant, "w");
    assert_non_null(f);
    fputs("[motors]\nTorqueConstant1 = -1\n", f);
    fclose(f);
    char args[600];
    snprintf(args, sizeof args, "coulomb --plant %s", bad_plant);
    assert_int_equal(run(args), 1);
    expect_out("bad_plant.params:2: TorqueConstant1 = -1: must be in (0, 100]");
    assert_int_equal(run("coulomb --plant"), 1);
    expect_out("--plant needs a FILE");
    assert_int_equal(run("coulomb --speed 3"), 1);
    expect_out("unexpected argument '--speed'");
    assert_int_equal(run("--help"), 0);
    expect_out("identify");
}

/* SIGTERM during an experiment: it ends at its next bus cycle saying so, status 1 (there is
 * no result to print), not the default 143. `identify` runs ~3 s of twin time: the signal
 * 0.3 s after the start comes in its runs. */
static void test_sigterm_ends_it_saying_so(void **state)
{
    (void)state;
    int fd[2];
    assert_int_equal(pipe(fd), 0);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        dup2(fd[1], STDERR_FILENO);
        close(fd[0]);
        execl(plc, plc, "experiment", "identify", (char *)NULL);
        _exit(127);
    }
    close(fd[1]);
    struct timespec wait = {0, 300000000L};
    nanosleep(&wait, NULL);
    kill(pid, SIGTERM);
    int status;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    ssize_t n = read(fd[0], out, sizeof out - 1);
    close(fd[0]);
    out[n > 0 ? n : 0] = '\0';
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 1);
    expect_out("interrupted by a signal");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_json),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_sigterm_ends_it_saying_so),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
