/* test_error_text.c -- ErrorHandling's text builder (tasks/error_text.h) against C's own
 * printf, the specification of the texts it replaces: "%.3f" and "%.1f" on a million values of every
 * magnitude the lag can take, on the decimal half-way points (x.xxx5, where the rounding is
 * decided by the last bits of the binary value), on exact ties (odd multiples of 1/16) and
 * on the edges (zero, -0, 1e9, non-finite); "%d" and "%.Ns" with truncation at the buffer. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <math.h>
#include <string.h>

#include <cmocka.h>

#include "tasks/error_text.h"

/* text_fixedN(x) against printf's fmt for x: the same bytes. */
static void check_fixed(double x, const char *fmt, void (*fixed)(TextBuf *, double),
                        const char *name)
{
    char want[64], got[64];
    TextBuf t;
    snprintf(want, sizeof want, fmt, x);
    text_init(&t, got, sizeof got);
    fixed(&t, x);
    if (strcmp(want, got) != 0)
        fail_msg("%.17g: printf \"%s\", %s \"%s\"", x, want, name, got);
}

static void check_fixed3(double x)
{
    check_fixed(x, "%.3f", text_fixed3, "text_fixed3");
}

static void check_fixed1(double x)
{
    check_fixed(x, "%.1f", text_fixed1, "text_fixed1");
}

static uint64_t rng = 0x9e3779b97f4a7c15u;
static uint64_t next(void)   /* xorshift64*: a fixed, portable sequence */
{
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    return rng * 2685821657736338717u;
}

static void test_fixed3_random(void **state)
{
    (void)state;
    for (int k = 0; k < 1000000; k++) {
        /* log-uniform over 1e-6 .. 1e9 (the whole range before the fallback), both signs */
        double u = (double)(next() >> 11) / 9007199254740992.0;
        double x = pow(10.0, -6.0 + 15.0 * u);
        check_fixed3(next() & 1 ? -x : x);
        check_fixed1(next() & 1 ? -x : x);
    }
}

/* The half-way points k/1000 + 0.0005 are not binary numbers: the double next to them, and
 * its neighbours, round up or down by their last bits. */
static void test_fixed3_half_way(void **state)
{
    (void)state;
    for (int k = 0; k < 200000; k++) {
        double base = (k + 0.5) / 1000.0;
        double x = base;
        for (int s = 0; s < 3; s++)
            x = nextafter(x, 0.0);
        for (int s = 0; s < 7; s++, x = nextafter(x, INFINITY)) {
            check_fixed3(x);
            check_fixed3(-x);
        }
    }
    for (int j = 1; j < 20000; j += 2) {   /* exact ties: j/16 = m + 0.0625 ... (half to even) */
        check_fixed3(j / 16.0);
        check_fixed3(-j / 16.0);
    }
}

/* "%.1f" (the mm of a refused path's safe stop): the half-way points k/10 + 0.05, and the
 * exact ties m + 0.25, m + 0.75 */
static void test_fixed1_half_way(void **state)
{
    (void)state;
    for (int k = 0; k < 200000; k++) {
        double x = (k + 0.5) / 10.0;
        for (int s = 0; s < 3; s++)
            x = nextafter(x, 0.0);
        for (int s = 0; s < 7; s++, x = nextafter(x, INFINITY)) {
            check_fixed1(x);
            check_fixed1(-x);
        }
    }
    for (int j = 1; j < 20000; j += 2) {
        check_fixed1(j / 4.0);
        check_fixed1(-j / 4.0);
    }
}

static void test_fixed3_edges(void **state)
{
    (void)state;
    const double x[] = {0.0, -0.0, 0.5, 0.0005, -0.0004999, 0.9995, 999999999.9995,
                        1e9, -1e9, 1e300, 5e-324, INFINITY, -INFINITY, NAN};
    for (size_t k = 0; k < sizeof x / sizeof x[0]; k++) {
        check_fixed3(x[k]);
        check_fixed1(x[k]);
    }
}

static void test_str_int_and_cut(void **state)
{
    (void)state;
    char want[16], got[16];
    volatile size_t n = sizeof want;   /* not a constant: the cut is what is tested */
    TextBuf t;
    /* the entry formats cut as snprintf cuts: at the buffer, and "%.Ns" at N */
    snprintf(want, n, "axis %d: %.4s %.3f", -7, "abcdefgh", 12.34567);
    text_init(&t, got, sizeof got);
    text_str(&t, "axis ", 5);
    text_int(&t, -7);
    text_str(&t, ": ", 2);
    text_str(&t, "abcdefgh", 4);
    text_str(&t, " ", 1);
    text_fixed3(&t, 12.34567);
    assert_string_equal(got, want);
    snprintf(want, sizeof want, "%d", 2147483647);
    text_init(&t, got, sizeof got);
    text_int(&t, 2147483647);
    assert_string_equal(got, want);
    snprintf(want, sizeof want, "%d", (int)-2147483647 - 1);
    text_init(&t, got, sizeof got);
    text_int(&t, (int)-2147483647 - 1);
    assert_string_equal(got, want);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fixed3_random),
        cmocka_unit_test(test_fixed3_half_way),
        cmocka_unit_test(test_fixed1_half_way),
        cmocka_unit_test(test_fixed3_edges),
        cmocka_unit_test(test_str_int_and_cut),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
