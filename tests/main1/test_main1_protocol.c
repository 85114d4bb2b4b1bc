/* test_main1_protocol.c -- the command protocol: the command table covers every command
 * code and reads the text form; each refusal carries its MainReason code (asserted here,
 * not the sentence); the client and request numbers come back in the reply; the Start motors
 * page's per-axis power in 8.3's order ends in motors on. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "tasks/main/command_table.h"
#include "tests/main1/main1_harness.h"

static void test_table_covers_every_code(void **state)
{
    (void)state;
    for (int32_t code = CMD_NONE + 1; code < MAIN1_COMMAND_CODES; code++) {
        int n = 0;
        for (int i = 0; i < command_table_count; i++)
            n += command_table[i].code == code;
        if (n != 1)
            fail_msg("command code %d has %d rows in the command table", code, n);
    }
    for (int i = 0; i < REASON_COUNT; i++) {
        assert_string_not_equal(main_reason_name(i), "?");
        for (int j = 0; j < i; j++)
            assert_string_not_equal(main_reason_name(i), main_reason_name(j));
    }
    assert_string_equal(main_reason_name(REASON_COUNT), "?");
    assert_string_equal(main_reason_name(-1), "?");
}

static void test_text_form(void **state)
{
    (void)state;
    MainCommand c;
    char why[160];
    assert_int_equal(command_parse("move -0.1 -0.75 0.3 80", &c, why, sizeof why), 0);
    assert_int_equal(c.code, CMD_MOVE);
    assert_true(c.target[0] == -0.1 && c.target[1] == -0.75 && c.target[2] == 0.3);
    assert_true(c.acc == 80.0);
    assert_int_equal(command_parse("  jog   line 1 0 0 0.5 2 1", &c, why, sizeof why), 0);
    assert_int_equal(c.code, CMD_JOG_LINE);
    assert_true(c.dir[0] == 1.0 && c.speed == 0.5 && c.acc == 2.0 && c.profile == 1);
    assert_int_equal(command_parse("jog circle 0 0 16 800", &c, why, sizeof why), 0);
    assert_int_equal(c.code, CMD_JOG_CIRCLE);
    assert_true(c.centre[2] == 0.0 && c.speed == 16.0 && c.acc == 800.0);
    assert_int_equal(command_parse("jog speed 0.2 1", &c, why, sizeof why), 0);
    assert_int_equal(c.code, CMD_JOG_SPEED);
    assert_int_equal(command_parse("ff dm 0.5", &c, why, sizeof why), 0);
    assert_true(c.code == CMD_FF_SOURCE && c.ff == MODEL_FF_DM && c.switchspeed == 0.5);
    assert_int_equal(command_parse("axis on 3", &c, why, sizeof why), 0);
    assert_true(c.code == CMD_AXIS_POWER && c.axis == 3);
    assert_int_equal(command_parse("home", &c, why, sizeof why), 0);
    assert_true(c.code == CMD_HOME && c.acc > 0.0);
    assert_int_equal(command_parse("motors on", &c, why, sizeof why), 0);
    assert_int_equal(c.code, CMD_MOTORS_ON);
    assert_int_equal(command_parse("param set", &c, why, sizeof why), 0);
    assert_int_equal(c.code, CMD_PARAM_SET);

    static const struct { const char *line, *says; } bad[] = {
        {"move 0 -0.7", "move needs X Y Z ACC"},
        {"move 0 -0.7 0 80 1", "too many"},
        {"move 0 -0.7 nan 80", "not a finite number"},
        {"move 0 -0.7 0x 80", "not a finite number"},
        {"ff fast", "'fast' is not none, param, dm or exact"},
        {"axis on 1.5", "not an axis number"},
        {"motors sideways", "unknown command"},
        {"jog", "unknown command"},
        {"", "unknown command"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        why[0] = '\0';
        assert_int_equal(command_parse(bad[k].line, &c, why, sizeof why), -1);
        if (!strstr(why, bad[k].says))
            fail_msg("'%s': '%s' does not say '%s'", bad[k].line, why, bad[k].says);
    }
}

static void test_codes_and_echo(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_cycles(5);
    MainReply r = h_send((MainCommand){.code = CMD_MOVE, .target = {-0.1, -0.75, 0.3}, .acc = 80.0,
                                       .client = 7, .request = 41}, 10);
    assert_false(r.accepted);
    assert_int_equal(r.code, REASON_MOTORS_OFF);
    assert_int_equal(r.client, 7);
    assert_int_equal(r.request, 41);
    r = h_send((MainCommand){.code = 99, .client = 3, .request = 1}, 10);
    assert_int_equal(r.code, REASON_UNKNOWN_COMMAND);
    assert_int_equal(r.client, 3);
    r = h_send((MainCommand){.code = CMD_JOG_SPEED, .speed = 0.1, .acc = 1.0}, 10);
    assert_int_equal(r.code, REASON_MOTORS_OFF);
    r = h_send((MainCommand){.code = CMD_AXIS_POWER, .axis = 5}, 10);
    assert_int_equal(r.code, REASON_BAD_ARGUMENT);
    r = h_send((MainCommand){.code = CMD_STOP, .client = 2, .request = 9}, 10);
    assert_true(r.accepted);
    assert_int_equal(r.code, REASON_NONE);
    assert_int_equal(r.request, 9);
    h_finish();
}

/* 8.3's Start motors page: axes 2-4 refused before axis 1 is powered and homed, then one by
 * one; motors on once all four are, and a move is taken. */
static void test_axis_power_in_order(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_cycles(5);
    MainReply r = h_send((MainCommand){.code = CMD_AXIS_POWER, .axis = 2}, 10);
    assert_false(r.accepted);
    assert_int_equal(r.code, REASON_AXIS_ORDER);
    assert_int_equal(h_status().axes_ready, 0);   /* the refused one moved nothing */
    r = h_send((MainCommand){.code = CMD_AXIS_POWER, .axis = 1}, 10);
    assert_true(r.accepted);
    int k = 0;
    for (; k < 2500 && !(h_status().axes_ready & 1u); k++)   /* 1 s: MOTORS_STEP_TIMEOUT_S */
        h_cycle();
    assert_int_equal(h_status().axes_ready, 1u);   /* axis 1 only */
    assert_false(h_status().motors_on);
    for (int32_t axis = 2; axis <= 4; axis++) {
        r = h_send((MainCommand){.code = CMD_AXIS_POWER, .axis = axis}, 10);
        if (!r.accepted)
            fail_msg("axis %d: %s", axis, r.reason);
    }
    for (k = 0; k < 2500 && !h_status().motors_on; k++)
        h_cycle();
    MainStatus s = h_status();
    if (!s.motors_on)
        fail_msg("motors not on: %s", s.message);
    assert_int_equal(s.axes_ready, 0xf);
    h_finish();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table_covers_every_code),
        cmocka_unit_test(test_text_form),
        cmocka_unit_test(test_codes_and_echo),
        cmocka_unit_test(test_axis_power_in_order),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
