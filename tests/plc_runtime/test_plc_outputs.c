/* test_plc_outputs.c -- what `plc run` writes never destroys what it reads or another of its
 * outputs (--trace, --profile, --retain against the task table, the cost table, each other,
 * by device and inode after links), and every write is checked: a full or closed target is a
 * message and a non-zero exit status, never a cut file passed off as whole. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "tests/support/cli_run.h"

static char plc[512], dir[256];
static char out[1 << 16];

static int run(const char *fmt, ...)
{
    char args[1536];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    return cli_run(plc, args, out, sizeof out);
}

/* "plc ARGS" with stderr captured and stdout sent to target (/dev/null, /dev/full). */
static int run_to(const char *target, const char *fmt, ...)
{
    char args[1536], cmd[2300];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    snprintf(cmd, sizeof cmd, "%s %s 2>&1 >%s", plc, args, target);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t k = fread(out, 1, sizeof out - 1, p);
    out[k] = '\0';
    int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void expect_out(const char *text)
{
    cli_expect(out, text);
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

static void copy(const char *from, const char *to)
{
    static char buf[1 << 16];
    long n = slurp(from, buf, sizeof buf);
    assert_true(n > 0);
    FILE *f = fopen(to, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(buf, 1, (size_t)n, f), (size_t)n);
    fclose(f);
}

static int setup(void **state)
{
    (void)state;
    if (cli_binary("plc", plc, sizeof plc) != 0)
        return -1;
    snprintf(dir, sizeof dir, "/tmp/plc_outputs.%ld", (long)getpid());
    mkdir(dir, 0700);
    char sock[300];
    snprintf(sock, sizeof sock, "%s/console.sock", dir);
    setenv("PLC_CONSOLE_SOCKET", sock, 1); /* the shipped table's console: a private path */
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd) == 0 ? 0 : -1;
}

/* The file's bytes stay those of the copy made before the run. */
static void expect_unchanged(const char *name, const char *original)
{
    static char a[1 << 16], b[1 << 16];
    long n = slurp(original, a, sizeof a);
    assert_int_equal(slurp(name, b, sizeof b), n);
    assert_memory_equal(a, b, (size_t)n);
}

/* An output naming the task table (directly, through a symbolic link, through another path
 * of the same folder), the cost table or another output: refused naming both, exit 1, the
 * inputs byte for byte as they were and no output written. */
static void test_outputs_never_name_inputs(void **state)
{
    (void)state;
    char cfg[300], link[300], costs[300], other[300];
    snprintf(cfg, sizeof cfg, "%s/tasks.cfg", dir);
    snprintf(link, sizeof link, "%s/link.cfg", dir);
    snprintf(costs, sizeof costs, "%s/costs.cfg", dir);
    snprintf(other, sizeof other, "%s/out.json", dir);
    copy("tasks/tasks.cfg", cfg);
    copy("tasks/costs.cfg", costs); /* tasks.cfg names cost_table = costs.cfg beside it */
    unlink(link);
    assert_int_equal(symlink(cfg, link), 0);
    const char *opt[] = {"--trace", "--profile", "--retain"};
    for (int k = 0; k < 3; k++) {
        assert_int_equal(run("run --config %s --emulate x20cp1486 --cycles 5 --quiet %s %s", cfg,
                             opt[k], cfg), 1);
        expect_out("is the task table");
        expect_out("refused, nothing written");
        expect_unchanged(cfg, "tasks/tasks.cfg");
        assert_int_equal(run("run --config %s --emulate x20cp1486 --cycles 5 --quiet %s %s", cfg,
                             opt[k], link), 1);
        expect_out("is the task table");
        expect_unchanged(cfg, "tasks/tasks.cfg");
        assert_int_equal(run("run --config %s --emulate x20cp1486 --cycles 5 --quiet %s %s/../%s/"
                             "costs.cfg", cfg, opt[k], dir, strrchr(dir, '/') + 1), 1);
        expect_out("is the cost table");
        expect_unchanged(costs, "tasks/costs.cfg");
    }
    /* Two outputs on one file that does not exist yet: refused, and it still does not. */
    assert_int_equal(run("run --config %s --emulate x20cp1486 --cycles 5 --quiet --trace %s "
                         "--profile %s/./out.json", cfg, other, dir), 1);
    expect_out("are the same file");
    assert_int_equal(access(other, F_OK), -1);
    assert_int_equal(run("run --config %s --emulate x20cp1486 --cycles 5 --quiet --trace %s "
                         "--retain %s", cfg, other, other), 1);
    expect_out("--trace");
    expect_out("--retain");
    expect_out("are the same file");
    /* Distinct outputs beside the inputs are fine. */
    assert_int_equal(run("run --config %s --emulate x20cp1486 --cycles 5 --quiet --trace %s",
                         cfg, other), 0);
    expect_unchanged(cfg, "tasks/tasks.cfg");
}

/* A full target (/dev/full: every flush fails with ENOSPC) for the trace (JSON and VCD), the
 * profile and the standard output of every command that prints: a message naming it and a
 * non-zero exit status (each used to exit 0, the trace silently cut). */
static void test_full_targets_are_errors(void **state)
{
    (void)state;
    const char *L = "--config plc_runtime/examples/load.cfg --emulate x20cp1486 --duration 0.2 "
                    "--quiet";
    assert_int_equal(run_to("/dev/null", "run %s --trace /dev/full", L), 1);
    expect_out("--trace /dev/full: cannot write: No space left on device: the file is incomplete");
    assert_int_equal(run_to("/dev/null", "run %s --profile /dev/full", L), 1);
    expect_out("--profile /dev/full: cannot write: No space left on device");
    const char *cmd[] = {"config", "vars --config plc_runtime/examples/load.cfg", "programs",
                         "drivers", "services", "help", "check --config plc_runtime/examples/load.cfg",
                         "run --config plc_runtime/examples/load.cfg --emulate x20cp1486 "
                         "--cycles 5 --quiet", "demo tour", "experiment step"};
    for (size_t k = 0; k < sizeof cmd / sizeof cmd[0]; k++) {
        int rc = run_to("/dev/full", "%s", cmd[k]);
        if (rc == 0 || !strstr(out, "plc: standard output: cannot write: No space left on device"))
            fail_msg("plc %s > /dev/full: status %d, said: %s", cmd[k], rc, out);
    }
}

/* A read-only target: a message with the reason (at the start, or for root, whose open
 * succeeds, at the write), exit 1, the file unchanged. */
static void test_read_only_targets_refused(void **state)
{
    (void)state;
    char ro[300];
    snprintf(ro, sizeof ro, "%s/ro.json", dir);
    copy("plc_runtime/examples/load.cfg", ro);
    assert_int_equal(chmod(ro, 0444), 0);
    /* root writes a read-only file all the same: then /proc/version, read-only for root too */
    const char *target = access(ro, W_OK) == 0 ? "/proc/version" : ro;
    const char *opt[] = {"--trace", "--profile"};
    for (int k = 0; k < 2; k++) {
        assert_int_equal(run("run --config plc_runtime/examples/load.cfg --emulate x20cp1486 "
                             "--cycles 5 --quiet %s %s", opt[k], target), 1);
        expect_out(opt[k]);
        expect_out(target == ro ? "Permission denied" : "cannot write"); /* root: EIO */
        expect_unchanged(ro, "plc_runtime/examples/load.cfg");
    }
}

/* The trace's size limit: at --trace-max the events stop, the file stays well-formed JSON
 * whose last event says where it was cut, within the limit, and a warning names the file and
 * the option (the run's status stays that of the run). */
static void test_trace_size_limit(void **state)
{
    (void)state;
    static char buf[1 << 18];
    char tr[300];
    snprintf(tr, sizeof tr, "%s/cut.json", dir);
    assert_int_equal(run_to("/dev/null", "run --config plc_runtime/examples/load.cfg --emulate "
                            "x20cp1486 --duration 10 --quiet --trace %s --trace-max 64k", tr), 0);
    expect_out("the size limit was reached");
    expect_out("--trace-max");
    long n = slurp(tr, buf, sizeof buf);
    assert_true(n > 0 && n <= 65536);
    assert_true(n > 65536 - 1024); /* filled to the limit, less the end's reserve */
    const char *end = "\"args\":{\"limit_bytes\":65536}}\n]}\n";
    assert_string_equal(buf + n - strlen(end), end);
    assert_non_null(strstr(buf, "trace size limit reached"));
    assert_int_equal(run("run --config plc_runtime/examples/load.cfg --emulate x20cp1486 "
                         "--cycles 5 --trace %s --trace-max 100", tr), 1);
    expect_out("--trace-max: '100' is not a size of at least 4096 bytes");
    assert_int_equal(run("run --config plc_runtime/examples/load.cfg --emulate x20cp1486 "
                         "--cycles 5 --trace-max 1M"), 1);
    expect_out("--trace-max needs --trace FILE");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_outputs_never_name_inputs),
        cmocka_unit_test(test_full_targets_are_errors),
        cmocka_unit_test(test_read_only_targets_refused),
        cmocka_unit_test(test_trace_size_limit),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
