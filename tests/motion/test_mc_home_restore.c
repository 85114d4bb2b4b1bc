/* test_mc_home_restore.c -- MC_Home's modes (tasks/motion/mc_home.c) against the fake drive of
 * fake_drive.h: mcHOME_DEFAULT homes directly at the first homing and restores the position
 * after an encoder fault lost the reference (B&R's ncRESTORE_POS: the count kept, no step in the
 * set position), a refused restore is Error MC_ERR_RESTORE_REFUSED with the axis unhomed (no
 * cyclic move starts) and the next default homing direct; a restore with nothing to restore is
 * refused. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "tests/motion/axis_rig.h"

static int setup(void **state)
{
    (void)state;
    rig_bind(0.22);   /* rad motor: AxisConfig's 0.01 rad arm x GearRatio 22 */
    return 0;
}

static void power_on(MC_Power_typ *p)
{
    p->Axis = &ax;
    p->Enable = 1;
    for (int k = 0; k < 10 && !p->Status; k++) {
        bus();
        MC_Power(p);
    }
    assert_true(p->Status);
}

/* Runs a default homing to its end; returns the block (Done or Error). */
static MC_Home_typ home_default(void)
{
    MC_Home_typ h = {.Axis = &ax, .Execute = 1, .Position = 0.0, .HomingMode = mcHOME_DEFAULT};
    for (int k = 0; k < 10 && !h.Done && !h.Error; k++) {
        bus();
        MC_Home(&h);
    }
    return h;
}

/* Homed directly, then moved to 0.5 rad; the resolver fault; MC_Reset and MC_Power: the axis is
 * powered at 0.5 + (what the fault's stop left), unhomed. */
static MC_Power_typ homed_then_lost(double moved_while_lost)
{
    MC_Power_typ p = {0};
    power_on(&p);
    MC_Home_typ h = home_default();
    assert_true(h.Done && !h.Restored);
    assert_int_equal(drv.rx.home_mode, DRIVE_HOME_DIRECT);
    drv.pos += 0.5; /* where the robot went (the fake's axis takes any position) */
    cmd.s_set = ax.s_cmd = ax.s_last = st.s_act + 0.5;
    fake_drive_fault(&drv, DRIVE_ERR_ENCODER, 0);
    for (int k = 0; k < 4; k++) {
        bus();
        MC_Power(&p);
    }
    assert_int_equal(ax.state, MC_STATE_ERRORSTOP);
    drv.pos += moved_while_lost;   /* the brake caught it here */
    p.Enable = 0;
    MC_Reset_typ r = {.Axis = &ax, .Execute = 1};
    for (int k = 0; k < 20 && !r.Done; k++) {
        bus();
        MC_Power(&p);
        MC_Reset(&r);
    }
    assert_true(r.Done);
    for (int k = 0; k < 4; k++) {
        bus();
        MC_Power(&p);
    }
    p = (MC_Power_typ){0};
    power_on(&p);
    assert_false(st.status & DRIVE_ST_HOMED);
    return p;
}

static void test_first_homing_is_direct(void **state)
{
    (void)state;
    MC_Power_typ p = {0};
    power_on(&p);
    MC_Home_typ h = home_default();
    assert_true(h.Done);
    assert_false(h.Restored);
    assert_int_equal(drv.rx.home_mode, DRIVE_HOME_DIRECT);
    assert_true(fabs(st.s_act - 0.0) < 1e-12); /* the counter set to Position */
}

/* After the lost reference the default homing restores: the drive keeps its count (the fake's
 * offset is unchanged), so s_act is the true position, 0.5 + 0.147 rad here (finding 9's 0.147
 * rad motor), not Position 0 as a direct homing would make it; the set position does not step. */
static void test_lost_reference_is_restored(void **state)
{
    (void)state;
    homed_then_lost(0.147);
    double s_before = cmd.s_set, truth = drv.pos + drv.offset;
    MC_Home_typ h = home_default();
    assert_true(h.Done);
    assert_true(h.Restored);
    assert_false(h.Error);
    assert_int_equal(drv.rx.home_mode, DRIVE_HOME_RESTORE);
    assert_true(st.status & DRIVE_ST_HOMED);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    assert_true(cmd.s_set == s_before);             /* no step */
    assert_true(fabs(st.s_act - truth) < 1e-12);    /* the count kept */
    assert_true(fabs(st.s_act - 0.647) < 1e-9);
    /* a cyclic move may start now */
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = cmd.s_set};
    bus();
    MC_BR_MoveCyclicPosition(&m);
    assert_false(m.Error);
    assert_true(m.Active || m.Busy);
}

/* The drive refuses (the motor may have turned half a revolution unseen): Error with its own
 * ErrorID and text, the axis unhomed in Standstill (no cyclic move), not ErrorStop; the next
 * default homing is direct (the operator brought the robot home, 8.3). */
static void test_refused_restore(void **state)
{
    (void)state;
    homed_then_lost(4.0);
    drv.restore_refuse = 1;
    MC_Home_typ h = home_default();
    assert_true(h.Error);
    assert_int_equal(h.ErrorID, MC_ERR_RESTORE_REFUSED);
    assert_string_equal(mc_error_text(h.ErrorID), "lost reference not restorable: home by hand");
    assert_false(h.Done || h.Busy || h.Restored);
    assert_false(st.status & DRIVE_ST_HOMED);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    assert_false(cmd.control & DRIVE_CTRL_SET_HOME);
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = cmd.s_set};
    bus();
    MC_BR_MoveCyclicPosition(&m);
    assert_true(m.Error);
    assert_int_equal(m.ErrorID, MC_ERR_NOT_HOMED);
    m.Enable = 0;
    MC_BR_MoveCyclicPosition(&m);
    h = home_default();
    assert_true(h.Done && !h.Restored);
    assert_int_equal(drv.rx.home_mode, DRIVE_HOME_DIRECT);
    assert_true(fabs(st.s_act - 0.0) < 1e-12);
}

/* The reference lost and the drive keeps no count to restore (a drive power cycle: no
 * REF_KEPT): the default homing is direct, as at the first homing (the start rule of
 * axis_start.c asks the home position for it), not a restore the drive would refuse. */
static void test_no_kept_count_homes_directly(void **state)
{
    (void)state;
    homed_then_lost(0.0);
    drv.had_home = 0;
    for (unsigned k = 0; k < MC_ROUND_TRIP_CYCLES; k++)   /* the status shows it a round trip later */
        bus();
    assert_false(st.status & DRIVE_ST_REF_KEPT);
    MC_Home_typ h = home_default();
    assert_true(h.Done);
    assert_false(h.Restored || h.Error);
    assert_int_equal(drv.rx.home_mode, DRIVE_HOME_DIRECT);
    assert_true(st.status & DRIVE_ST_HOMED);
    assert_true(fabs(st.s_act - 0.0) < 1e-12); /* the counter set to Position */
}

static void test_restore_without_reference_is_refused(void **state)
{
    (void)state;
    MC_Power_typ p = {0};
    power_on(&p);
    MC_Home_typ h = {.Axis = &ax, .Execute = 1, .HomingMode = mcHOME_RESTORE_POS};
    bus();
    MC_Home(&h);
    assert_true(h.Error);
    assert_int_equal(h.ErrorID, MC_ERR_NO_REFERENCE);
    assert_false(cmd.control & DRIVE_CTRL_SET_HOME);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    MC_Home_typ bad = {.Axis = &ax, .Execute = 1, .HomingMode = 7};
    MC_Home(&bad);
    assert_int_equal(bad.ErrorID, MC_ERR_BAD_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_first_homing_is_direct, setup),
        cmocka_unit_test_setup(test_lost_reference_is_restored, setup),
        cmocka_unit_test_setup(test_refused_restore, setup),
        cmocka_unit_test_setup(test_no_kept_count_homes_directly, setup),
        cmocka_unit_test_setup(test_restore_without_reference_is_refused, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
