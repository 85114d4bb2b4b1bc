/* test_drive_params.c -- the drive parameter file (twin/acopos.params): the shipped
 * file loads and every axis passes validation; [axisN] overrides [all]; and each refusal (I/O,
 * syntax, unknown section or key, duplicate, not a number, out of range, missing, fields that do
 * not fit together) names file, line, section and key, and leaves the set in force untouched. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>
#include "twin/drive_params.h"

#define SHIPPED "twin/acopos.params"

/* A complete [all] section: every field, valid values (the shipped axis-1 gains). */
static const char *ALL =
    "[all]\n"
    "torque_constant = 0.6\n"     /* line 2 */
    "current_max = 14\n"
    "current_tau = 0.0001\n"
    "pos_kv = 74\n"
    "pos_tn = 0\n"
    "speed_kv = 1.1\n"
    "speed_tn = 0.0017\n"
    "speed_max = 628\n"
    "torque_max = 8\n"            /* line 10 */
    "lag_limit = 1\n"
    "ff_kv_torque = 0\n"
    "ff_inertia = 0\n"
    "ff_torque_pos = 0\n"
    "ff_torque_neg = 0\n"
    "resolver_counts = 65536\n"
    "brake_delay = 0.025\n"       /* line 17 */
    "quickstop_decel = 4000\n";  /* line 18 */

static char path[64];

static const char *write_file(const char *head, const char *tail)
{
    FILE *f;
    int fd;
    snprintf(path, sizeof path, "/tmp/test_drive_params_XXXXXX");
    fd = mkstemp(path);
    assert_true(fd >= 0);
    f = fdopen(fd, "w");
    fputs(head, f);
    fputs(tail, f);
    fclose(f);
    return path;
}

/* Loads text over a marked set; on refusal checks the set is untouched and returns the error. */
static int load_text(const char *head, const char *tail, DriveParamSet *set, ParseError *e)
{
    DriveParamSet before;
    int rc;
    memset(set, 0, sizeof *set);
    set->axis[2].speed_kv = 42.0; /* the set in force */
    before = *set;
    rc = drive_params_load(write_file(head, tail), set, e);
    unlink(path);
    if (rc != 0)
        assert_memory_equal(set, &before, sizeof before);
    return rc;
}

static void expect_refusal(const char *head, const char *tail, ParseErrorCode code, int line,
                           const char *section, const char *key, const char *reason_part)
{
    DriveParamSet set;
    ParseError e;
    char text[PARSE_ERROR_TEXT_MAX];
    memset(&e, 0, sizeof e);
    assert_int_equal(load_text(head, tail, &set, &e), -1);
    printf("  refused: %s [%s] %s: %s\n", parse_error_code_name(e.code), e.section, e.key,
           parse_error_text(&e, text, sizeof text));
    assert_int_equal(e.code, code);
    assert_int_equal(e.line, line);
    assert_string_equal(e.section, section);
    assert_string_equal(e.key, key);
    assert_string_equal(e.file, path);
    assert_non_null(strstr(e.reason, reason_part));
}

static void test_shipped_file_loads(void **state)
{
    DriveParamSet set;
    ParseError e;
    int a;
    (void)state;
    assert_int_equal(drive_params_load(SHIPPED, &set, &e), 0);
    for (a = 0; a < DRIVE_AXES; a++) {
        assert_int_equal(drive_params_validate(&set.axis[a], a, &e), 0);
        assert_true(set.axis[a].torque_max == 8.0); /* MODEL.md MotorTorqueMax (issue 8: 8.0) */
        assert_true(set.axis[a].speed_max == 628.0); /* MODEL.md MotorSpeedMax */
    }
    /* axes 1-3 are one motor and arm: the same table; axis 4 has its own speed gain */
    assert_memory_equal(&set.axis[0], &set.axis[1], sizeof set.axis[0]);
    assert_memory_equal(&set.axis[0], &set.axis[2], sizeof set.axis[0]);
    assert_true(set.axis[3].speed_kv < set.axis[0].speed_kv);
}

static void test_axis_section_overrides_all(void **state)
{
    DriveParamSet set;
    ParseError e;
    (void)state;
    /* [axis2] before [all] in the file still wins for axis 2 */
    assert_int_equal(load_text("[axis2]\nspeed_kv = 2.5\n", ALL, &set, &e), 0);
    assert_true(set.axis[1].speed_kv == 2.5);
    assert_true(set.axis[0].speed_kv == 1.1 && set.axis[3].speed_kv == 1.1);
    assert_true(set.axis[2].brake_delay == 0.025);
}

static void test_refusals(void **state)
{
    DriveParamSet set;
    ParseError e;
    (void)state;
    /* I/O */
    assert_int_equal(drive_params_load("/nonexistent/acopos.params", &set, &e), -1);
    assert_int_equal(e.code, PARSE_ERR_IO);
    assert_non_null(strstr(e.reason, "cannot open"));
    /* syntax: a line that is neither header nor key = value */
    expect_refusal(ALL, "this is not a line\n", PARSE_ERR_SYNTAX, 19, "", "", "syntax error");
    /* what inih would drop silently (common/ini_lines.h, as the parameter file): text after a
     * section header, a CR without LF */
    expect_refusal(ALL, "[axis2] speed_kv = 2.5\n", PARSE_ERR_SYNTAX, 19, "", "",
                   "text after the section header");
    expect_refusal(ALL, "[axis2]\rspeed_kv = 2.5\n", PARSE_ERR_SYNTAX, 19, "", "",
                   "carriage return without a line feed");
    /* a FIFO or device is refused by its kind, without blocking */
    assert_int_equal(drive_params_load("/dev/null", &set, &e), -1);
    assert_int_equal(e.code, PARSE_ERR_IO);
    assert_non_null(strstr(e.reason, "not a regular file (a character device)"));
    /* unknown section, unknown key with a suggestion, key before any section */
    expect_refusal(ALL, "[axis5]\n", PARSE_ERR_UNKNOWN, 19, "axis5", "", "unknown section [axis5]");
    expect_refusal(ALL, "[axis1]\nSpeed_KV = 1\n", PARSE_ERR_UNKNOWN, 20, "axis1", "Speed_KV",
                   "did you mean speed_kv");
    expect_refusal("pos_kv = 1\n", ALL, PARSE_ERR_SYNTAX, 1, "", "pos_kv", "before any [section]");
    /* duplicate in one section (the same key in [all] and [axisN] is an override, not this) */
    expect_refusal(ALL, "pos_kv = 50\n", PARSE_ERR_DUPLICATE, 19, "all", "pos_kv", "first set on line 5");
    /* not a finite number */
    expect_refusal(ALL, "[axis3]\ncurrent_tau = 0.1ms\n", PARSE_ERR_VALUE, 20, "axis3", "current_tau",
                   "not a finite number");
    expect_refusal(ALL, "[axis3]\nspeed_max = inf\n", PARSE_ERR_VALUE, 20, "axis3", "speed_max",
                   "not a finite number");
    expect_refusal(ALL, "[axis3]\nspeed_max = nan\n", PARSE_ERR_VALUE, 20, "axis3", "speed_max",
                   "not a finite number");
    /* out of range: a sign, a unit slip (us for s, rpm for rad/s), an integral time below two
     * samples, a fractional count; a value from [all] is blamed on [all]'s line */
    expect_refusal(ALL, "[axis1]\ntorque_constant = -0.6\n", PARSE_ERR_VALUE, 20, "axis1",
                   "torque_constant", "outside 0.01..20");
    expect_refusal(ALL, "[axis4]\ncurrent_tau = 100\n", PARSE_ERR_VALUE, 20, "axis4", "current_tau",
                   "outside");
    expect_refusal(ALL, "[axis2]\nspeed_max = 6000\n", PARSE_ERR_VALUE, 20, "axis2", "speed_max",
                   "outside 1..2000");
    expect_refusal(ALL, "[axis2]\nspeed_tn = 0.0001\n", PARSE_ERR_VALUE, 20, "axis2", "speed_tn",
                   "(or 0: off)");
    expect_refusal(ALL, "[axis2]\nff_torque_neg = 0.17\n", PARSE_ERR_VALUE, 20, "axis2",
                   "ff_torque_neg", "outside -100..0");
    expect_refusal(ALL, "[axis2]\nquickstop_decel = 0\n", PARSE_ERR_VALUE, 20, "axis2",
                   "quickstop_decel", "outside 1..1e+06");
    expect_refusal(ALL, "[axis2]\nresolver_counts = 4096.5\n", PARSE_ERR_VALUE, 20, "axis2",
                   "resolver_counts", "not a whole number");
    {
        char all_bad[1024];
        snprintf(all_bad, sizeof all_bad, "%s", ALL);
        memcpy(strstr(all_bad, "pos_kv = 74"), "pos_kv = -7", 11);
        expect_refusal(all_bad, "", PARSE_ERR_VALUE, 5, "all", "pos_kv", "outside 0..1000 (set in [all])");
    }
    /* missing: a field no section gives for an axis */
    expect_refusal("[all]\ntorque_constant = 0.6\n", "", PARSE_ERR_MISSING, 0, "axis1", "current_max",
                   "neither in [axis1] nor in [all]");
    /* fields that do not fit together */
    expect_refusal(ALL, "[axis1]\nlag_limit = 0.0001\nresolver_counts = 64\n", PARSE_ERR_INVALID, 20,
                   "axis1", "lag_limit", "two resolver counts");
    expect_refusal(ALL, "[axis4]\ncurrent_max = 1\n", PARSE_ERR_INVALID, 10, "all", "torque_max",
                   "far above what current_max gives");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shipped_file_loads),
        cmocka_unit_test(test_axis_section_overrides_all),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
