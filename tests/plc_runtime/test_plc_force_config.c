/* test_plc_force_config.c -- the task table's [force] section: its patterns read and written
 * back, every bad [force] line refused naming its line, section and key, and the glob rule
 * the patterns follow ('*' and '?' wildcards, '[' ']' literal for array elements). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "plc_runtime/plc_config.h"

#define CLASS1 "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\nprograms = A\n"

static PlcConfig cfg;
static ParseError perr;

static void test_patterns_read_and_written_back(void **state)
{
    (void)state;
    static char text[8192];
    static PlcConfig back;
    assert_int_equal(plc_config_parse_string(&cfg, CLASS1 "[force]\nallow = Main1.status.state,"
                                             " gAxis0?.status.*  q[1]\n", "f.cfg", &perr), 0);
    assert_true(cfg.force.defined);
    assert_int_equal(cfg.force.line, 5);
    assert_int_equal(cfg.force.npatterns, 3);
    assert_string_equal(cfg.force.pattern[0], "Main1.status.state");
    assert_string_equal(cfg.force.pattern[1], "gAxis0?.status.*");
    assert_string_equal(cfg.force.pattern[2], "q[1]");
    FILE *f = fmemopen(text, sizeof text, "w");
    plc_config_write(f, &cfg);
    fclose(f);
    assert_non_null(strstr(text, "\n[force]\nallow = Main1.status.state, gAxis0?.status.*, q[1]\n"));
    assert_int_equal(plc_config_parse_string(&back, text, "f.cfg", &perr), 0);
    assert_int_equal(back.force.npatterns, 3);
    for (int i = 0; i < 3; i++)
        assert_string_equal(back.force.pattern[i], cfg.force.pattern[i]);
    /* No [force]: forcing off, nothing written. */
    assert_int_equal(plc_config_parse_string(&cfg, CLASS1, "f.cfg", &perr), 0);
    assert_false(cfg.force.defined);
    f = fmemopen(text, sizeof text, "w");
    plc_config_write(f, &cfg);
    fclose(f);
    assert_null(strstr(text, "[force]"));
}

static void expect(const char *text, int line, const char *key, ParseErrorCode code,
                   const char *reason)
{
    char msg[PARSE_ERROR_TEXT_MAX];
    memset(&perr, 0, sizeof perr);
    assert_int_equal(plc_config_parse_string(&cfg, text, "s.cfg", &perr), -1);
    parse_error_text(&perr, msg, sizeof msg);
    if (perr.line != line || strcmp(perr.section, "force") != 0 || strcmp(perr.key, key) != 0 ||
        perr.code != code || !strstr(msg, reason))
        fail_msg("expected s.cfg:%d [force] '%s' %s '%s', got %s:%d [%s] '%s' %s: %s", line, key,
                 parse_error_code_name(code), reason, perr.file, perr.line, perr.section, perr.key,
                 parse_error_code_name(perr.code), msg);
}

static void test_bad_force_lines_name_the_line(void **state)
{
    (void)state;
    char many[2048] = CLASS1 "[force]\nallow =";
    expect(CLASS1 "[force]\nallow = Main1.status, Main1.re$ply\n", 6, "allow", PARSE_ERR_VALUE,
           "s.cfg:6: bad pattern 'Main1.re$ply' in [force] allow");
    expect(CLASS1 "[force]\nallow = Main1\ndeny = Main1\n", 7, "deny", PARSE_ERR_UNKNOWN,
           "s.cfg:7: unknown key 'deny' in [force] (allow)");
    expect(CLASS1 "[force]\nallow = a\nallow = b\n", 7, "allow", PARSE_ERR_DUPLICATE,
           "duplicate key 'allow'");
    expect(CLASS1 "[force]\nallow = ,\n", 6, "allow", PARSE_ERR_VALUE, "no pattern in [force] allow");
    expect(CLASS1 "\n[force]\n# nothing allowed\n", 6, "allow", PARSE_ERR_MISSING,
           "s.cfg:6: missing field 'allow' in [force]");
    for (int i = 0; i <= PLC_FORCE_PATTERNS_MAX; i++)
        snprintf(many + strlen(many), sizeof many - strlen(many), " v%d", i);
    strcat(many, "\n");
    expect(many, 6, "allow", PARSE_ERR_LIMIT, "too many patterns in [force] allow (at most 32)");
    char longer[256];
    snprintf(longer, sizeof longer, CLASS1 "[force]\nallow = %0*d\n", PLC_FORCE_PATTERN_MAX, 0);
    expect(longer, 6, "allow", PARSE_ERR_VALUE, "bad pattern");
    /* A second [force]: refused on its own header line. */
    memset(&perr, 0, sizeof perr);
    assert_int_equal(plc_config_parse_string(&cfg, CLASS1 "[force]\nallow = a\n[force]\nallow = b\n",
                                             "s.cfg", &perr), -1);
    assert_int_equal(perr.line, 7);
    assert_int_equal(perr.code, PARSE_ERR_DUPLICATE);
    assert_non_null(strstr(perr.reason, "duplicate section [force] (first on line 5)"));
}

static void test_glob(void **state)
{
    (void)state;
    assert_true(plc_glob_match("gAxis01.status.*", "gAxis01.status.word", 0));
    assert_false(plc_glob_match("gAxis01.status.*", "gAxis01.status", 0));
    assert_true(plc_glob_match("gAxis0?.status.*", "gAxis03.status.x", 0));
    assert_false(plc_glob_match("gAxis0?.status.*", "gAxis10.status.x", 0));
    assert_true(plc_glob_match("*", "anything.at[3].all", 0));
    assert_true(plc_glob_match("*.state", "Main1.status.state", 0));
    assert_false(plc_glob_match("*.state", "Main1.status.stateword", 0));
    assert_true(plc_glob_match("q[1]", "q[1]", 0)); /* '[' is literal: array elements */
    assert_false(plc_glob_match("q[1]", "q1", 0));
    assert_true(plc_glob_match("a*b*c", "aXbYbZc", 0));
    assert_false(plc_glob_match("a*b*c", "aXbYbZ", 0));
    assert_false(plc_glob_match("", "a", 0));
    /* prefix: some text starting with s matches. */
    assert_true(plc_glob_match("gAxis0?.status.*", "gAxis01.", 1));
    assert_true(plc_glob_match("q[1]", "q[", 1));
    assert_false(plc_glob_match("q[1]", "q.", 1));
    assert_false(plc_glob_match("Main1.x", "Main2.", 1));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_patterns_read_and_written_back),
        cmocka_unit_test(test_bad_force_lines_name_the_line),
        cmocka_unit_test(test_glob),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
