/* test_main1_dm_restart.c -- thesis 8.2's model start with the real model programs (Initial,
 * Jacobian1, NeWmoving in class #3, NewDynamic in class #5) under Main1 with ideal drives:
 * with ff = dm, a motion commanded before DynModel2 has run at the rest pose (within one
 * class-#5 cycle, 62.4 ms, of the last motion's end) starts DynModel1 with no hand-over, so
 * from Initial's state, which must be that of the rest pose (tests/soak/README.md, finding 5:
 * it was the last home's and DynModel1 failed "outside the model's valid range"), and the
 * first move after power-on at home, where Initial had never been asked (NOT_INITIALISED);
 * MOTORS_OFF just after a motion, while the delayed set values still move the axes; and the
 * restart after a stop, which must send the rest pose, not the delay line's history. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "robot/dynmodel.h"
#include "tests/main1/main1_harness.h"

static ModelOutput dm_output(const char *name)
{
    ModelOutput o;
    int h = plc_client_find(H.rt, name);
    assert_true(h >= 0);
    assert_int_equal(plc_client_read(H.rt, h, &model_type_output, &o), 0);
    return o;
}

/* The model's own projection onto the set values from a state of this pose converges in
 * its CONITER iterations (tests/models); from another pose's state it does not
 * (NOT_CONVERGED), or leaves the shaft's range (OUT_OF_RANGE, what the soak saw). */
static void assert_model_ok(const char *name)
{
    ModelOutput o = dm_output(name);
    assert_int_not_equal(o.status, DYNMODEL_NOT_CONVERGED);
    assert_int_not_equal(o.status, DYNMODEL_OUT_OF_RANGE);
    assert_int_not_equal(o.status, DYNMODEL_DIVERGED);
    assert_int_not_equal(o.status, DYNMODEL_NOT_INITIALISED);
}

/* Cycles until STATE_WAIT, each checked: no error, both models' steps fine. */
static void until_wait_clean(int max)
{
    for (int k = 0; k < max; k++) {
        h_cycle();
        MainStatus s = h_status();
        assert_false(s.error);
        assert_model_ok(MODEL_PV_DM1);
        assert_model_ok(MODEL_PV_DM2);
        if (k > 10 && s.state == STATE_WAIT)
            return;
    }
    fail_msg("not back at rest in %d cycles", max);
}

static void home(void)
{
    assert_true(h_send((MainCommand){.code = CMD_HOME, .acc = 50.0}, 10).accepted);
    until_wait_clean(20000);
    MainStatus s = h_status();   /* the set pose is home (IK of FK(0): 1e-9 rad); at_home, the */
    for (int i = 0; i < 4; i++)  /* axes' own, comes up to D cycles later (test_main1_home.c) */
        assert_true(fabs(s.theta[i]) < 1e-9);
}

/* Home (Initial there), a move away, then the next commands each `gap` cycles after the
 * last one ended: each reaches its target with ff = dm, no stop. */
static void quick_second_command(int gap)
{
    h_start(h_table_dm);
    h_motors_on(MODEL_FF_DM);
    h_cycles(250);
    assert_true(h_move(0.2, -0.85, 0.1, 50.0).accepted);
    until_wait_clean(20000);
    home();
    h_cycles(250);
    assert_true(h_move(0.2, -0.85, 0.1, 50.0).accepted);
    until_wait_clean(20000);
    h_cycles(gap);
    assert_true(h_move(-0.15, -0.8, -0.2, 50.0).accepted);
    until_wait_clean(20000);
    h_cycles(gap);
    home();
    h_cycles(gap);
    assert_true(h_move(0.1, -0.7, 0.2, 50.0).accepted);
    until_wait_clean(20000);
    MainStatus s = h_status();
    assert_false(s.error);
    /* the ideal drives follow within 1 ms: the set pose is reached to rounding, 1e-9 m */
    assert_true(fabs(s.p_set[0] - 0.1) < 1e-9 && fabs(s.p_set[1] + 0.7) < 1e-9 &&
                fabs(s.p_set[2] - 0.2) < 1e-9);
    h_finish();
}

static void test_second_command_next_cycle(void **state)
{
    (void)state;
    quick_second_command(1);
}

static void test_second_command_within_class5_cycle(void **state)
{
    (void)state;
    quick_second_command(5);    /* 2 ms: seed 1 at t = 13.928 s */
    quick_second_command(100);  /* 40 ms */
}

/* MOTORS_OFF right after a motion with ff = dm: DynModel2 at rest has the delay D = 157
 * cycles (12.2), so the axes still get the braking ramp's set values for up to 62.8 ms;
 * switching off then (the set value jumps to the actual position) was a step over the
 * speed limit, ErrorStop (soak seed 1, t = 64.35 s). Refused with a reason until the rest
 * pose reaches the axes, then accepted, no error. */
static void test_motors_off_after_motion(void **state)
{
    (void)state;
    h_start(h_table_dm);
    h_motors_on(MODEL_FF_DM);
    h_cycles(250);
    assert_true(h_move(0.2, -0.85, 0.1, 50.0).accepted);
    until_wait_clean(20000);
    MainReply r = h_code(CMD_MOTORS_OFF);
    assert_false(r.accepted);
    assert_string_equal(r.reason,
                        "motors off: the axes are still reaching the rest pose (delay compensation)");
    h_cycles(160);   /* D = 157 cycles, + 3 */
    r = h_code(CMD_MOTORS_OFF);
    assert_true(r.accepted);
    for (int k = 0; k < 500; k++) {
        h_cycle();
        assert_false(h_status().error);
    }
    assert_false(h_status().motors_on);
    h_finish();
}

/* A drive fault at the end of a jog with ff = dm, the axes still on their way (D cycles behind
 * the set pose): ErrorHandling stops them (MC_Stop ramps, the set values following the actual
 * positions), RESET restarts them where they stand. The delay line (12.2,
 * D = 157 cycles for DynModel2 at rest) had gone on recording the ramp while the motors were
 * not commanded; once they were on again it sent that history, D cycles old: the set values
 * jumped back onto the ramp and ran along it (soak finding 9, seed 3 at 63.42 s: 0.147 rad
 * motor on axis 2, whose count a homing had moved meanwhile, and both arms at the 8 N m
 * limit). After the restart every axis must hold the pose it restarted at: the robot is at
 * rest and nothing was commanded. 1e-9 rad motor: rounding of the gear ratio's product. */
static void test_restart_after_stop_holds_rest_pose(void **state)
{
    (void)state;
    h_start(h_table_dm);
    h_motors_on(MODEL_FF_DM);
    h_cycles(250);
    /* a jog below switchspeed (0.5 m/s) runs on DynModel2, D = 157 cycles (the soak: a jog,
     * then a home move 26 cycles later, which kept most of that delay) */
    assert_true(h_send((MainCommand){.code = CMD_JOG_LINE, .dir = {1, 0, 0}, .speed = 0.2,
                                     .acc = 2.0}, 10).accepted);
    h_cycles(500);
    assert_true(h_code(CMD_STOP).accepted);
    until_wait_clean(20000);   /* the set pose at rest, the axes still D cycles behind it */
    fake_drive_fault(&H.drv[1], DRIVE_ERR_LAG, 0);   /* gone with the next FAULT_RESET */
    h_until_state(STATE_ERROR, 10);
    int still = 0;
    for (int k = 0; k < 2500 && !still; k++) {   /* MC_Stop's ramps end */
        h_cycle();
        still = 1;
        for (int i = 0; i < 3; i++)
            still &= fabs(H.drv[i].meas.v_act) < 1e-6;
    }
    assert_true(still);
    assert_true(h_code(CMD_RESET).accepted);
    for (int k = 0; k < 2500 && !h_status().motors_on; k++)
        h_cycle();
    assert_true(h_status().motors_on);
    double s0[3];
    for (int i = 0; i < 3; i++)
        s0[i] = h_axis(i).s_set;
    for (int k = 0; k < 400; k++) {   /* > D = 157 cycles */
        h_cycle();
        assert_false(h_status().error);
        for (int i = 0; i < 3; i++) {
            double ds = h_axis(i).s_set - s0[i];
            if (fabs(ds) > 1e-9)
                fail_msg("cycle %d after the restart: axis %d set value moved %.6g rad motor", k,
                         i + 1, ds);
        }
    }
    h_finish();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_second_command_next_cycle),
        cmocka_unit_test(test_second_command_within_class5_cycle),
        cmocka_unit_test(test_motors_off_after_motion),
        cmocka_unit_test(test_restart_after_stop_holds_rest_pose),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
