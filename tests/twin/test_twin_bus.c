/* test_twin_bus.c -- the twin's composition (twin.h) on its own: the exact bus timing (a
 * command acts one bus cycle after the bus took it, a status arrives one bus cycle after the
 * drive measured it), four axes holding against gravity with the brakes open, an end stop
 * turned into the drive fault END_STOP with the plant finite, byte-identical twins. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "twin/twin.h"
#include "robot/dynamics.h"

#define TWO_PI 6.283185307179586
#define QUANTUM (TWO_PI / 65536) /* rad: one resolver count of the shipped table */

static DriveParamSet dp;
static PlantParams pp;

/* The shipped drive table and MODEL.md's robot, the motors' true torque constants equal to
 * the drives' (no mismatch: the composition is under test, not the identification). */
static void load_params(void)
{
    ParseError err;
    char text[PARSE_ERROR_TEXT_MAX];
    if (drive_params_load("twin/acopos.params", &dp, &err) != 0)
        fail_msg("%s", parse_error_text(&err, text, sizeof text));
    plant_params_default(&pp);
    for (int i = 0; i < DRIVE_AXES; i++)
        pp.torque_constant[i] = dp.axis[i].torque_constant;
}

static void start(Twin *tw)
{
    const double home[4] = {0, 0, 0, 0};
    ParseError err;
    load_params();
    assert_int_equal(twin_init(tw, &dp, &pp, home, &err), 0);
}

static Twin tw, tw2;

/* A command given to bus cycle m acts in the drive from t_{m+1} (measured at t_{m+2}) and its
 * status comes back from bus cycle m+3: ENABLE and then a step of s_set in lag_error. */
static void test_timing(void **state)
{
    (void)state;
    start(&tw);
    DriveCommand cmd[DRIVE_AXES];
    DriveStatus st[DRIVE_AXES];
    memset(cmd, 0, sizeof cmd);
    const int m = 5;
    for (int n = 0; n < 20; n++) {
        if (n == m)
            cmd[0].control = DRIVE_CTRL_ENABLE;
        twin_bus_cycle(&tw, cmd, st);
        assert_true(st[0].status & DRIVE_ST_READY);
        int enabled = (st[0].status & DRIVE_ST_ENABLED) != 0;
        if (enabled != (n >= m + 3))
            fail_msg("bus cycle %d: ENABLED %d (ENABLE given in bus cycle %d)", n, enabled, m);
        assert_false(st[1].status & DRIVE_ST_ENABLED); /* the other axes were not asked */
    }
    /* A set-position step of 100 resolver counts at bus cycle k: the position loop sees it at
     * t_{k+1}, the lag error measured at t_{k+2} returns from bus cycle k+3. Before, the
     * lag is the holding one (a few counts: the axis is held with its brake closed). */
    const int k = 30;
    double s0 = st[0].s_act, step = 100 * QUANTUM;
    for (int n = 20; n < 40; n++) {
        cmd[0].s_set = n >= k ? s0 + step : s0;
        twin_bus_cycle(&tw, cmd, st);
        double lag = st[0].lag_error;
        if (n < k + 3 && fabs(lag) > 3 * QUANTUM)
            fail_msg("bus cycle %d: lag %g before the step arrived", n, lag);
        /* The lag at the position sample that took the step: the step, less what the axis has
         * not moved yet (nothing: it starts from rest), within a count. */
        if (n == k + 3 && fabs(lag - step) > 2 * QUANTUM)
            fail_msg("bus cycle %d: lag %g, expected the step %g", n, lag, step);
    }
    assert_int_equal(tw.stats.bus_cycles, 40);
    assert_int_equal(tw.t_ns, 40 * (int64_t)TWIN_BUS_CYCLE_NS);
    twin_free(&tw);
}

/* Four axes enabled, brakes released, holding home for 1 s, once with MODEL.md's friction
 * (at home its Coulomb level, 0.17 N m, exceeds gravity's 0.137 N m: the axes stick) and once
 * without Coulomb friction, where the drives must carry the arms' weight: the speed loop's
 * integrator takes it, the lag error settles within a few resolver counts, no fault. */
static void hold_four_axes(double coulomb)
{
    const double home[4] = {0, 0, 0, 0};
    ParseError err;
    load_params();
    pp.robot.FrictionCoulomb = coulomb;
    assert_int_equal(twin_init(&tw, &dp, &pp, home, &err), 0);
    DriveCommand cmd[DRIVE_AXES];
    DriveStatus st[DRIVE_AXES];
    memset(cmd, 0, sizeof cmd);
    twin_bus_cycle(&tw, cmd, st);
    for (int i = 0; i < DRIVE_AXES; i++) {
        cmd[i].s_set = st[i].s_act;
        cmd[i].control = DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE;
    }
    double worst[DRIVE_AXES] = {0};
    const int n = 2500; /* 1 s */
    for (int c = 1; c < n; c++) {
        twin_bus_cycle(&tw, cmd, st);
        for (int i = 0; i < DRIVE_AXES; i++) {
            assert_false(st[i].status & DRIVE_ST_FAULT);
            assert_true(isfinite(st[i].s_act) && isfinite(st[i].torque_act));
            if (c > n / 2 && fabs(st[i].lag_error) > worst[i])
                worst[i] = fabs(st[i].lag_error); /* the last 0.5 s: settled */
        }
    }
    for (int i = 0; i < DRIVE_AXES; i++) {
        assert_true(st[i].status & DRIVE_ST_ENABLED);
        assert_true(st[i].status & DRIVE_ST_BRAKE_OPEN);
        print_message("axis %d: holding lag <= %.2f counts, torque %.4f N m\n", i + 1,
                      worst[i] / QUANTUM, st[i].torque_act);
        /* zero static lag (PI speed loop); 4 counts of quantisation dither */
        assert_true(worst[i] <= 4 * QUANTUM);
    }
    /* At rest the drive's torque and the plant's static friction together hold the robot:
     * the drive's torque is within FrictionCoulomb of the holding torque of MODEL.md's
     * inverse dynamics at home (axis 4: no friction, no gravity torque), plus 0.01 N m for
     * the current dither of a count of quantisation (speed_kv x 0.5 rad/s x 0.6 N m/A
     * filtered, far below). */
    const double z[4] = {0, 0, 0, 0};
    double tau[4];
    assert_int_equal(dyn_inverse_dynamics(&pp.robot, z, z, z, 0, tau), DYN_OK);
    for (int i = 0; i < DRIVE_AXES; i++) {
        double fc = i < 3 ? pp.robot.FrictionCoulomb : 0.0;
        print_message("axis %d: holding torque (model) %.4f N m, drive %.4f N m\n", i + 1,
                      tau[i], st[i].torque_act);
        assert_true(fabs(st[i].torque_act - tau[i]) <= fc + 0.01);
    }
    twin_free(&tw);
}

static void test_hold_four_axes(void **state)
{
    (void)state;
    load_params();
    hold_four_axes(pp.robot.FrictionCoulomb);
    hold_four_axes(0.0);
}

/* Torque mode on axis 1, +1.5 N m with the brake open: the arm swings up into its end stop
 * (ThetaMax); the drive reports END_STOP, switches off, and the plant stays finite. */
static void test_end_stop_fault(void **state)
{
    (void)state;
    start(&tw);
    DriveCommand cmd[DRIVE_AXES];
    DriveStatus st[DRIVE_AXES];
    memset(cmd, 0, sizeof cmd);
    cmd[0].control = DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE;
    cmd[0].mode = DRIVE_MODE_TORQUE;
    cmd[0].torque_load = 1.5;
    int faulted = -1;
    for (int c = 0; c < 5000 && faulted < 0; c++) {
        twin_bus_cycle(&tw, cmd, st);
        if (st[0].status & DRIVE_ST_FAULT)
            faulted = c;
    }
    assert_true(faulted > 0);
    assert_int_equal(st[0].error_id, DRIVE_ERR_END_STOP);
    assert_false(st[0].status & DRIVE_ST_ENABLED);
    assert_true(tw.stats.end_stops >= 1);
    double theta[4], dtheta[4];
    plant_arm_state(tw.plant, theta, dtheta);
    /* at its upper stop, to the resolution of the stop's root (1e-9 rad arm side is far below
     * a resolver count, 2 pi / 65536 / 22) */
    assert_true(fabs(theta[0] - pp.robot.ThetaMax) < 1e-6);
    for (int i = 0; i < 4; i++)
        assert_true(isfinite(theta[i]) && isfinite(dtheta[i]));
    twin_free(&tw);
}

/* A resolver fault on axis 2 while it holds, injected before bus cycle m: the drive sees it
 * at its next sample (the world's fault, no bus delay), so the status measured at t_{m+1}
 * carries it and comes back from bus cycle m+2; the drive is off with its brake closing, the
 * other axes hold on, the plant stays finite. With the resolver back, FAULT_RESET's rising
 * edge clears it. */
static void test_encoder_fault(void **state)
{
    (void)state;
    start(&tw);
    DriveCommand cmd[DRIVE_AXES];
    DriveStatus st[DRIVE_AXES];
    memset(cmd, 0, sizeof cmd);
    twin_bus_cycle(&tw, cmd, st);
    for (int i = 0; i < DRIVE_AXES; i++) {
        cmd[i].s_set = st[i].s_act;
        cmd[i].control = DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE;
    }
    const int m = 200;
    for (int n = 1; n < m + 10; n++) {
        if (n == m)
            twin_set_encoder_fault(&tw, 1, 1);
        twin_bus_cycle(&tw, cmd, st);
        int fault = (st[1].status & DRIVE_ST_FAULT) != 0;
        if (fault != (n >= m + 2))
            fail_msg("bus cycle %d: FAULT %d (resolver fault from bus cycle %d)", n, fault, m);
        assert_false(st[0].status & DRIVE_ST_FAULT);
    }
    assert_int_equal(st[1].error_id, DRIVE_ERR_ENCODER);
    assert_false(st[1].status & DRIVE_ST_ENABLED);
    assert_true(st[0].status & DRIVE_ST_ENABLED);
    double theta[4], dtheta[4];
    plant_arm_state(tw.plant, theta, dtheta);
    for (int i = 0; i < 4; i++)
        assert_true(isfinite(theta[i]) && isfinite(dtheta[i]));
    /* resolver back; ENABLE low, a FAULT_RESET edge, then it may be switched on again */
    twin_set_encoder_fault(&tw, 1, 0);
    cmd[1].control = 0;
    for (int n = 0; n < 5; n++)
        twin_bus_cycle(&tw, cmd, st);
    cmd[1].control = DRIVE_CTRL_FAULT_RESET;
    for (int n = 0; n < 5; n++)
        twin_bus_cycle(&tw, cmd, st);
    assert_false(st[1].status & DRIVE_ST_FAULT);
    assert_true(st[1].status & DRIVE_ST_READY);
    twin_free(&tw);
}

/* Two twins fed the same commands: bit-identical statuses. */
static void test_deterministic(void **state)
{
    (void)state;
    start(&tw);
    start(&tw2);
    DriveCommand cmd[DRIVE_AXES];
    DriveStatus a[DRIVE_AXES], b[DRIVE_AXES];
    memset(cmd, 0, sizeof cmd);
    for (int c = 0; c < 1500; c++) {
        for (int i = 0; i < DRIVE_AXES; i++) {
            cmd[i].control = c > 10 ? DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE : 0;
            cmd[i].s_set = 0.02 * sin(TWO_PI * c / 1000.0); /* a slow sine, motor side */
        }
        twin_bus_cycle(&tw, cmd, a);
        twin_bus_cycle(&tw2, cmd, b);
        assert_memory_equal(a, b, sizeof a);
    }
    twin_free(&tw);
    twin_free(&tw2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_timing),
        cmocka_unit_test(test_hold_four_axes),
        cmocka_unit_test(test_end_stop_fault),
        cmocka_unit_test(test_encoder_fault),
        cmocka_unit_test(test_deterministic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
