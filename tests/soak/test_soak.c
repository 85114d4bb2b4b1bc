/* test_soak.c -- the soak (tests/soak/soak.h) in `make test`: a few virtual minutes of the
 * whole application on the twin under the random operator with no invariant violated; the
 * same seed gives the same run; and a narrowed limit makes the checks fire (they can fail). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "tests/soak/soak.h"

#define SHORT_S 180.0   /* s virtual: ~3 min, every kind of command and of fault several times */

static void test_short_soak(void **state)
{
    (void)state;
    SoakOptions o = {.seed = 1, .virtual_s = SHORT_S};
    SoakStats st;
    assert_int_equal(soak_run(&o, &st), 0);
    soak_print(stdout, &st);
    assert_int_equal(st.violations, 0);
    assert_true(st.virtual_s >= SHORT_S - 1e-3);
    /* the operator did what the soak claims: the robot moved most of the time, commands of
     * every kind were answered, faults of every kind were injected and recovered from */
    assert_true(st.moving_instants * 2 > st.instants);
    assert_int_equal(st.answered, st.commands);
    for (int c = CMD_MOVE; c <= CMD_MOTORS_OFF; c++)
        assert_true(st.sent[c] > 0);
    for (int k = 0; k < SOAK_FAULTS; k++)
        assert_true(st.faults[k] > 0);
    assert_true(st.recovered + 1 >= st.faults[0] + st.faults[1] + st.faults[2]);
    assert_true(st.params_applied > 0 && st.params_refused > 0);
    assert_true(st.invalid_refused == st.meant_invalid && st.meant_invalid > 0);
}

/* A seed replays its run exactly: the emulated timeline, the twin and the operator are
 * deterministic. */
static void test_seed_replays(void **state)
{
    (void)state;
    SoakOptions o = {.seed = 12345, .virtual_s = 20.0};
    static SoakStats a, b;
    assert_int_equal(soak_run(&o, &a), 0);
    assert_int_equal(soak_run(&o, &b), 0);
    assert_true(a.commands > 0);
    assert_int_equal(a.commands, b.commands);
    assert_memory_equal(a.sent, b.sent, sizeof a.sent);
    assert_memory_equal(a.accepted, b.accepted, sizeof a.accepted);
    assert_true(a.max_torque_nm == b.max_torque_nm);
    assert_true(a.max_ws_excess_m == b.max_ws_excess_m);
    o.seed = 12346;
    assert_int_equal(soak_run(&o, &b), 0);
    assert_true(memcmp(a.sent, b.sent, sizeof a.sent) != 0 || a.max_torque_nm != b.max_torque_nm);
}

/* The checks fire: a torque limit below what the moves need (MODEL.md: the 80 m/s^2 move
 * peaks at ~2.5 N m) and a workspace allowance below the tracking error are violations. */
static void test_checks_fire(void **state)
{
    (void)state;
    SoakOptions o = {.seed = 7, .virtual_s = 20.0, .torque_limit_nm = 1.0};
    SoakStats st;
    assert_int_equal(soak_run(&o, &st), 0);
    assert_true(st.violations > 0);
    assert_non_null(strstr(st.first_violation, "torque"));
    o = (SoakOptions){.seed = 7, .virtual_s = 20.0, .ws_tolerance_m = 1e-9};
    assert_int_equal(soak_run(&o, &st), 0);
    printf("first violation: %s\n", st.first_violation);
    assert_true(st.violations > 0 || st.max_ws_excess_m <= 1e-9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_short_soak),
        cmocka_unit_test(test_seed_replays),
        cmocka_unit_test(test_checks_fire),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
