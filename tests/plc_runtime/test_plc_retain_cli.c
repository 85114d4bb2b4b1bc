/* test_plc_retain_cli.c -- the executable's side of process variables: `plc vars` lists them
 * after init, `plc run --retain FILE` writes the RETAIN file and restores it on the next run,
 * `--cold` starts from the initial values, and the options' misuse exits 1 with a message. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "tests/support/cli_run.h"

static char plc[512], file[256];
static char out[1 << 16];

static int run(const char *args)
{
    return cli_run(plc, args, out, sizeof out);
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
    snprintf(file, sizeof file, "/tmp/plc_retain_cli.%ld.ret", (long)getpid());
    unlink(file);
    return access(plc, X_OK) == 0 ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char lock[300];
    unlink(file);
    snprintf(lock, sizeof lock, "/tmp/.%s.lock", strrchr(file, '/') + 1);
    unlink(lock);
    return 0;
}

static void test_vars_lists_after_init(void **state)
{
    (void)state;
    /* This build links no application: the listing is the header and says it is empty. */
    assert_int_equal(run("vars --config plc_runtime/examples/load.cfg"), 0);
    expect_out("name");
    expect_out("owner");
    expect_out("(no process variables declared)");
}

static void test_run_retain_warm_then_cold(void **state)
{
    (void)state;
    char args[512];
    snprintf(args, sizeof args, "run --config plc_runtime/examples/load.cfg --emulate x20cp1486 "
             "--cycles 10 --quiet --retain %s", file);
    assert_int_equal(run(args), 0);
    expect_out("no retain file yet");
    assert_int_equal(access(file, R_OK), 0);   /* written at the end of the run */
    assert_int_equal(run(args), 0);
    expect_out("warm restart: RETAIN variables restored");
    strcat(args, " --cold");
    assert_int_equal(run(args), 0);
    expect_out("cold reset");
}

static void test_retain_option_misuse(void **state)
{
    (void)state;
    assert_int_equal(run("run --cold --emulate x20cp1486 --stub-missing --cycles 1"), 1);
    expect_out("--cold needs --retain FILE");
    assert_int_equal(run("run --retain"), 1);
    expect_out("option --retain needs a value");
    /* A folder that does not exist: refused at the start (its lock cannot be created there,
     * nor could any save), not after a run that can never save. */
    assert_int_equal(run("run --config plc_runtime/examples/load.cfg --emulate x20cp1486 "
                         "--cycles 3 --quiet --retain /nonexistent/dir/x.ret"), 1);
    expect_out("cannot create its lock /nonexistent/dir/.x.ret.lock");
}

/* The whole of name into buf (n - 1 bytes at most); its length, -1 if it cannot be read. */
static long slurp(const char *name, char *buf, size_t n)
{
    FILE *f = fopen(name, "rb");
    if (!f)
        return -1;
    size_t k = fread(buf, 1, n - 1, f);
    buf[k] = '\0';
    fclose(f);
    return (long)k;
}

/* The operator's parameter file given as --retain by mistake: the start is refused naming the
 * file and why, exit 1, the file byte for byte as it was (it used to be replaced by a RETAIN
 * image, exit 0). With --cold it is kept aside as FILE.refused, the run starts cold and
 * saves its own file; the next warm start restores that one. */
static void test_retain_never_destroys_a_foreign_file(void **state)
{
    (void)state;
    static char want[1 << 16], got[1 << 16];
    char args[768], aside[300];
    long n = slurp("robot/default.params", want, sizeof want);
    assert_true(n > 0);
    FILE *f = fopen(file, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(want, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    snprintf(args, sizeof args, "run --config plc_runtime/examples/load.cfg --emulate x20cp1486 "
             "--cycles 10 --quiet --retain %s", file);
    assert_int_equal(run(args), 1);
    expect_out(file);
    expect_out("is not a retain file: the start is refused and the file left as it is");
    assert_int_equal(slurp(file, got, sizeof got), n);
    assert_memory_equal(want, got, (size_t)n);
    strcat(args, " --cold");
    assert_int_equal(run(args), 0);
    expect_out("is kept as");
    snprintf(aside, sizeof aside, "%s.refused", file);
    assert_int_equal(slurp(aside, got, sizeof got), n);
    assert_memory_equal(want, got, (size_t)n);
    unlink(aside);
    args[strlen(args) - strlen(" --cold")] = '\0';
    assert_int_equal(run(args), 0);
    expect_out("warm restart: RETAIN variables restored");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vars_lists_after_init),
        cmocka_unit_test(test_run_retain_warm_then_cold),
        cmocka_unit_test(test_retain_option_misuse),
        cmocka_unit_test(test_retain_never_destroys_a_foreign_file),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
