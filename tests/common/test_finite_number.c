/* test_finite_number.c -- common/finite_number.h, the rule the parameter file, the drive
 * table, the twin's plant file and the task configuration share for a numeric value: the
 * whole text is one finite number. Each reader's own refusal text is in its tests
 * (test_param_file, test_drive_params, test_plant_params, test_plc_config). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "common/finite_number.h"

static void accepted(const char *text, double want)
{
    double v = -12345.0;
    if (parse_finite_number(text, &v) != 0)
        fail_msg("'%s' refused", text);
    assert_true(v == want);   /* exact: each is a decimal strtod rounds the same way */
}

static void refused(const char *text)
{
    double v = -12345.0;
    if (parse_finite_number(text, &v) == 0)
        fail_msg("'%s' accepted as %g", text, v);
    assert_true(v == -12345.0);   /* a refused text leaves the value as it was */
}

static void test_whole_finite_number(void **state)
{
    (void)state;
    accepted("0.3", 0.3);
    accepted("-1e-3", -1e-3);
    accepted("22", 22.0);
    accepted("1.7976931348623157e308", 1.7976931348623157e308);   /* DBL_MAX */
    refused("");
    refused("0.3 kg");     /* a unit: the files' units are in the key's documentation */
    refused("0.8x");
    refused("1,5");        /* a decimal comma */
    refused("0.1ms");
    refused("inf");
    refused("-inf");
    refused("nan");
    refused("1e999");      /* overflows a double: strtod gives inf */
    refused("kg");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_whole_finite_number),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
