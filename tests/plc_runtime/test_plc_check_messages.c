/* test_plc_check_messages.c -- `plc check` checks what `plc run` checks (the I/O driver's
 * options by the driver's own code), a cost table refuses a program given twice as the task
 * table and the parameter file refuse a key twice, and the messages say what is wrong: a
 * zero cycle, a program name's limit, a UTF-8 byte-order mark in every file of the format,
 * control characters of a file escaped, never sent raw to the terminal. */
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

static void lack_out(const char *text)
{
    if (strstr(out, text))
        fail_msg("output has '%s':\n%s", text, out);
}

/* dir/name with the bytes of `from` (a file of the tree, or NULL) and then text. */
static void write_file(const char *name, const char *from, const char *prefix, const char *text)
{
    static char buf[1 << 16];
    char path[300];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(prefix, f);
    if (from) {
        FILE *g = fopen(from, "rb");
        assert_non_null(g);
        size_t n = fread(buf, 1, sizeof buf, g);
        fclose(g);
        fwrite(buf, 1, n, f);
    }
    fputs(text, f);
    fclose(f);
}

static int setup(void **state)
{
    (void)state;
    if (cli_binary("plc", plc, sizeof plc) != 0)
        return -1;
    snprintf(dir, sizeof dir, "/tmp/plc_checkmsg.%ld", (long)getpid());
    mkdir(dir, 0700);
    char sock[300];
    snprintf(sock, sizeof sock, "%s/console.sock", dir);
    setenv("PLC_CONSOLE_SOCKET", sock, 1);
    write_file("costs.cfg", "tasks/costs.cfg", "", ""); /* tasks.cfg names it beside itself */
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd) == 0 ? 0 : -1;
}

/* The shipped table with its [io] section's driver line followed by `extra`. */
static void table_with_io(const char *extra)
{
    static char buf[1 << 16];
    FILE *g = fopen("tasks/tasks.cfg", "rb");
    assert_non_null(g);
    size_t n = fread(buf, 1, sizeof buf - 1, g);
    fclose(g);
    buf[n] = '\0';
    char *at = strstr(buf, "driver = twin\n");
    assert_non_null(at);
    at += strlen("driver = twin\n");
    char path[300];
    snprintf(path, sizeof path, "%s/io.cfg", dir);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fwrite(buf, 1, (size_t)(at - buf), f);
    fputs(extra, f);
    fputs(at, f);
    fclose(f);
}

/* [io] options `plc run` refuses are refused by `plc check` too, with the same reason: a
 * missing drive_params file, a folder as one, an unknown key (each used to pass the check). */
static void test_check_refuses_what_run_refuses(void **state)
{
    (void)state;
    const char *extra[] = {"drive_params = /nonexistent/drive.params\n", "drive_params = /tmp\n",
                           "speed = 3\n"};
    const char *why[] = {"cannot open /nonexistent/drive.params", "not a regular file (a directory)",
                         "unknown option 'speed'"};
    for (int k = 0; k < 3; k++) {
        table_with_io(extra[k]);
        assert_int_equal(run("check --config %s/io.cfg", dir), 1);
        expect_out(why[k]);
        lack_out("\nok\n");
        assert_int_equal(run("run --config %s/io.cfg --emulate x20cp1486 --cycles 1 --quiet", dir),
                         1);
        expect_out(why[k]);
    }
    table_with_io(""); /* the table as shipped passes both */
    assert_int_equal(run("check --config %s/io.cfg", dir), 0);
    expect_out("ok");
}

/* A program given twice in the cost table: refused naming both lines (the first used to win
 * silently). */
static void test_cost_table_duplicate_refused(void **state)
{
    (void)state;
    write_file("costs.cfg", "tasks/costs.cfg", "", "Main1 = 5\n");
    table_with_io("");
    assert_int_equal(run("check --config %s/io.cfg", dir), 1);
    expect_out("duplicate entry 'Main1' in the cost table (first on line");
    write_file("costs.cfg", "tasks/costs.cfg", "", "");
}

static void test_messages_say_what_is_wrong(void **state)
{
    (void)state;
    /* cycle = 0: not "not a multiple of the system tick" */
    write_file("zero.cfg", NULL, "", "[class 1]\ncycle = 0 ms\ntolerance = 0.4 ms\nprograms = A\n");
    assert_int_equal(run("check --config %s/zero.cfg --stub-missing", dir), 1);
    expect_out("cycle of class 1 must be > 0");
    lack_out("not a multiple");
    /* a 32-character program name: the limit said */
    write_file("long.cfg", NULL, "", "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
               "programs = P234567890123456789012345678901x\n");
    assert_int_equal(run("check --config %s/long.cfg --stub-missing", dir), 1);
    expect_out("(1..31 chars of A-Z a-z 0-9 _)");
    /* an escape sequence in a file: echoed escaped, ESC never raw */
    write_file("esc.cfg", NULL, "", "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
               "programs = A\x1b[2J\n");
    assert_int_equal(run("check --config %s/esc.cfg --stub-missing", dir), 1);
    expect_out("\\x1b[2J");
    assert_null(strchr(out, '\x1b'));
}

/* A UTF-8 byte-order mark: refused alike, naming it, in the task table, the cost table and
 * the parameter file (only the task table refused it, with a syntax message). */
static void test_byte_order_mark_refused_everywhere(void **state)
{
    (void)state;
    const char *bom = "\xef\xbb\xbf";
    const char *why = "a UTF-8 byte-order mark at the start of the file";
    write_file("bom.cfg", "plc_runtime/examples/load.cfg", bom, "");
    assert_int_equal(run("check --config %s/bom.cfg", dir), 1);
    expect_out(why);
    write_file("costs.cfg", "tasks/costs.cfg", bom, "");
    table_with_io("");
    assert_int_equal(run("check --config %s/io.cfg", dir), 1);
    expect_out(why);
    write_file("costs.cfg", "tasks/costs.cfg", "", "");
    char delta[512], path[300];
    assert_int_equal(cli_binary("delta", delta, sizeof delta), 0);
    write_file("bom.params", "robot/default.params", bom, "");
    snprintf(path, sizeof path, "params check %s/bom.params", dir);
    assert_int_not_equal(cli_run(delta, path, out, sizeof out), 0);
    expect_out(why);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_check_refuses_what_run_refuses),
        cmocka_unit_test(test_cost_table_duplicate_refused),
        cmocka_unit_test(test_messages_say_what_is_wrong),
        cmocka_unit_test(test_byte_order_mark_refused_everywhere),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
