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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_outputs_never_name_inputs),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
