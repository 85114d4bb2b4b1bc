/* test_plcopen_rules.c -- PLCopen Motion Control Part 1 rule by rule on the fake drive rig
 * (axis_rig.h): one test per row of docs/plcopen.md's conformance table, named after the rule
 * (sd_: state diagram, ex_: Execute blocks, en_: Enable blocks, bm_: buffer modes, er_: error
 * handling). Expected numbers come from the rule and the rig's physics (T = 0.4 ms, 2 cycles
 * bus round trip, stop_decel 1000 rad/s^2, power_timeout_s 0.1 s). */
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
    rig_bind(0.01);   /* rad motor: the fake drive starts 0.002 rad off home, inside it */
    return 0;
}

static MC_Power_typ power_on(void)
{
    MC_Power_typ p = {.Axis = &ax, .Enable = 1};
    for (int k = 0; k < 10 && !p.Status; k++) {
        bus();
        MC_Power(&p);
    }
    assert_true(p.Status);
    return p;
}

static void home(void)
{
    MC_Home_typ h = {.Axis = &ax, .Execute = 1, .Position = 0.0};
    for (int k = 0; k < 10 && !h.Done; k++) {
        bus();
        MC_Home(&h);
    }
    assert_true(h.Done);
}

/* Done, Busy, Error, CommandAborted: at most one at a time (Part 1, the output rules). */
static void exclusive(uint8_t done, uint8_t busy, uint8_t error, uint8_t aborted)
{
    assert_true(done + busy + error + aborted <= 1);
}

/* A cyclic move from the actual position accelerating at 20000 rad/s^2 to v [rad/s], then
 * cruising until cycles have passed; the move stays enabled (m returned Active). */
static MC_BR_MoveCyclicPosition_typ move_at(double v, int cycles)
{
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = st.s_act};
    double s = st.s_act, vk = 0.0;
    for (int k = 0; k < cycles; k++) {
        bus();
        MC_BR_MoveCyclicPosition(&m);
        assert_true(m.Active);
        vk = vk + 20000.0 * T < v ? vk + 20000.0 * T : v;
        s += vk * T;
        m.CyclicPosition = s;
    }
    return m;
}

/* --- state diagram --- */

/* Disabled -> Standstill on MC_Power.Enable, once the drive reports enabled with open brake:
 * the status of the first cycle's command is back in the 3rd cycle (round trip 2). */
static void test_sd_disabled_to_standstill_on_power(void **state)
{
    (void)state;
    assert_int_equal(ax.state, MC_STATE_DISABLED);
    MC_Power_typ p = {.Axis = &ax, .Enable = 1};
    int k = 0;
    while (!p.Status && k < 10) {
        bus();
        MC_Power(&p);
        k++;
        if (!p.Status)
            assert_int_equal(ax.state, MC_STATE_DISABLED);
    }
    assert_int_equal(k, 1 + (int)MC_ROUND_TRIP_CYCLES);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
}

/* Any state but ErrorStop -> Disabled when MC_Power's Enable falls (Standstill, Homing,
 * SynchronizedMotion, Stopping); in ErrorStop it stays ErrorStop until MC_Reset, which then
 * goes to Disabled. */
static void test_sd_power_off_to_disabled_errorstop_stays(void **state)
{
    (void)state;
    for (int from = 0; from < 4; from++) {
        rig_bind(0.01);
        MC_Power_typ p = power_on();
        home();
        MC_Home_typ h = {.Axis = &ax, .Execute = 1};
        MC_Stop_typ s = {.Axis = &ax, .Execute = 1};
        if (from == 1) {
            bus();
            MC_Home(&h);
            assert_int_equal(ax.state, MC_STATE_HOMING);
        } else if (from == 2) {
            move_at(50.0, 10);
            assert_int_equal(ax.state, MC_STATE_SYNCHRONIZED_MOTION);
        } else if (from == 3) {
            move_at(50.0, 10);
            MC_Stop(&s);
            assert_int_equal(ax.state, MC_STATE_STOPPING);
        }
        p.Enable = 0;
        bus();
        MC_Power(&p);
        assert_int_equal(ax.state, MC_STATE_DISABLED);
        assert_false(cmd.control & DRIVE_CTRL_ENABLE);
    }
    rig_bind(0.01);
    MC_Power_typ p = power_on();
    fake_drive_fault(&drv, DRIVE_ERR_LAG, 0);
    bus();
    bus();
    assert_int_equal(ax.state, MC_STATE_ERRORSTOP);
    p.Enable = 0;
    MC_Power(&p);
    assert_int_equal(ax.state, MC_STATE_ERRORSTOP);
    MC_Reset_typ r = {.Axis = &ax, .Execute = 1};
    for (int k = 0; k < 20 && !r.Done; k++) {
        bus();
        MC_Reset(&r);
    }
    assert_true(r.Done);
    assert_int_equal(ax.state, MC_STATE_DISABLED);
}

/* MC_Home only from Standstill: Standstill -> Homing -> Standstill; refused (the state kept)
 * in Disabled (1002), ErrorStop (1003), Stopping (1005), SynchronizedMotion (1004). */
static void test_sd_homing_only_from_standstill(void **state)
{
    (void)state;
    MC_Home_typ h = {.Axis = &ax, .Execute = 1};
    bus();
    MC_Home(&h);
    assert_int_equal(h.ErrorID, MC_ERR_NOT_POWERED);
    assert_int_equal(ax.state, MC_STATE_DISABLED);
    power_on();
    h = (MC_Home_typ){.Axis = &ax, .Execute = 1};
    bus();
    MC_Home(&h);
    assert_true(h.Busy && h.Active);
    assert_int_equal(ax.state, MC_STATE_HOMING);
    while (h.Busy) {
        bus();
        MC_Home(&h);
    }
    assert_true(h.Done);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    move_at(50.0, 5);
    h = (MC_Home_typ){.Axis = &ax, .Execute = 1};
    MC_Home(&h);
    assert_int_equal(h.ErrorID, MC_ERR_STATE);
    assert_int_equal(ax.state, MC_STATE_SYNCHRONIZED_MOTION);
    MC_Stop_typ s = {.Axis = &ax, .Execute = 1};
    MC_Stop(&s);
    h = (MC_Home_typ){.Axis = &ax, .Execute = 1};
    MC_Home(&h);
    assert_int_equal(h.ErrorID, MC_ERR_STOPPING);
    assert_int_equal(ax.state, MC_STATE_STOPPING);
    fake_drive_fault(&drv, DRIVE_ERR_LAG, 0);
    bus();
    bus();
    h = (MC_Home_typ){.Axis = &ax, .Execute = 1};
    MC_Home(&h);
    assert_int_equal(h.ErrorID, MC_ERR_ERRORSTOP);
    assert_int_equal(ax.state, MC_STATE_ERRORSTOP);
}

/* SynchronizedMotion from Standstill (the cyclic move); refused in Homing (1004). */
static void test_sd_synchronized_from_standstill(void **state)
{
    (void)state;
    power_on();
    MC_Home_typ h = {.Axis = &ax, .Execute = 1};
    bus();
    MC_Home(&h);
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = st.s_act};
    MC_BR_MoveCyclicPosition(&m);
    assert_int_equal(m.ErrorID, MC_ERR_STATE);
    assert_int_equal(ax.state, MC_STATE_HOMING);
    while (h.Busy) {
        bus();
        MC_Home(&h);
    }
    m = (MC_BR_MoveCyclicPosition_typ){.Axis = &ax, .Enable = 1, .CyclicPosition = st.s_act};
    bus();
    MC_BR_MoveCyclicPosition(&m);
    assert_true(m.Active);
    assert_int_equal(ax.state, MC_STATE_SYNCHRONIZED_MOTION);
}

/* MC_Stop from every powered state but ErrorStop (Standstill, Homing, SynchronizedMotion):
 * Stopping, Done at rest, held while Execute is high, Standstill when it falls. */
static void test_sd_stop_from_every_powered_state(void **state)
{
    (void)state;
    for (int from = 0; from < 3; from++) {
        rig_bind(0.01);
        power_on();
        home();
        MC_Home_typ h = {.Axis = &ax, .Execute = 1};
        if (from == 1) {
            bus();
            MC_Home(&h);
        } else if (from == 2) {
            move_at(50.0, 10);
        }
        MC_Stop_typ s = {.Axis = &ax, .Execute = 1};
        bus();
        MC_Stop(&s);
        assert_int_equal(ax.state, MC_STATE_STOPPING);
        for (int k = 0; k < 200 && !s.Done; k++) {
            bus();
            MC_Stop(&s);
        }
        assert_true(s.Done);
        for (int k = 0; k < 5; k++) {
            bus();
            MC_Stop(&s);
            assert_int_equal(ax.state, MC_STATE_STOPPING);   /* held */
        }
        s.Execute = 0;
        bus();
        MC_Stop(&s);
        assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    }
}

/* While MC_Stop holds the axis (Stopping) every motion command is refused with 1005, the text
 * naming MC_Stop. */
static void test_sd_stopping_refuses_motion(void **state)
{
    (void)state;
    power_on();
    home();
    MC_Stop_typ s = {.Axis = &ax, .Execute = 1};
    bus();
    MC_Stop(&s);
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = st.s_act};
    MC_BR_MoveCyclicPosition(&m);
    MC_Home_typ h = {.Axis = &ax, .Execute = 1};
    MC_Home(&h);
    assert_int_equal(m.ErrorID, MC_ERR_STOPPING);
    assert_int_equal(h.ErrorID, MC_ERR_STOPPING);
    assert_non_null(strstr(mc_error_text(MC_ERR_STOPPING), "MC_Stop"));
    assert_int_equal(ax.state, MC_STATE_STOPPING);
}

/* A drive fault in every state (Standstill, Homing, SynchronizedMotion, Stopping) -> ErrorStop,
 * within the round trip of the fault's report (the fault is set in step k, reported in k+1). */
static void test_sd_error_in_any_state_to_errorstop(void **state)
{
    (void)state;
    for (int from = 0; from < 4; from++) {
        rig_bind(0.01);
        power_on();
        home();
        MC_Home_typ h = {.Axis = &ax, .Execute = 1};
        MC_Stop_typ s = {.Axis = &ax, .Execute = 1};
        if (from == 1) {
            bus();
            MC_Home(&h);
        } else if (from >= 2) {
            move_at(50.0, 10);
        }
        if (from == 3) {
            MC_Stop(&s);
        }
        MC_AxisState before = ax.state;
        fake_drive_fault(&drv, DRIVE_ERR_OVERSPEED, 0);
        bus();
        assert_int_equal(ax.state, before);   /* the fault is on the bus next step */
        bus();
        assert_int_equal(ax.state, MC_STATE_ERRORSTOP);
        assert_int_equal(ax.error_id, MC_ERR_DRIVE_FAULT);
    }
}

/* ErrorStop refuses every motion command (1003), MC_Power's rising Enable too, until MC_Reset. */
static void test_sd_errorstop_refuses_until_reset(void **state)
{
    (void)state;
    power_on();
    home();
    fake_drive_fault(&drv, DRIVE_ERR_LAG, 0);
    bus();
    bus();
    MC_Home_typ h = {.Axis = &ax, .Execute = 1};
    MC_Stop_typ s = {.Axis = &ax, .Execute = 1};
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = st.s_act};
    MC_Power_typ p = {.Axis = &ax, .Enable = 1};
    MC_Home(&h);
    MC_Stop(&s);
    MC_BR_MoveCyclicPosition(&m);
    MC_Power(&p);
    assert_int_equal(h.ErrorID, MC_ERR_ERRORSTOP);
    assert_int_equal(s.ErrorID, MC_ERR_ERRORSTOP);
    assert_int_equal(m.ErrorID, MC_ERR_ERRORSTOP);
    assert_int_equal(p.ErrorID, MC_ERR_ERRORSTOP);
    assert_false(cmd.control & DRIVE_CTRL_ENABLE);
}

/* MC_Reset: ErrorStop -> Standstill with the drive still on (an axis error, here a set step
 * over the speed limit), ErrorStop -> Disabled with the drive off (a drive fault). */
static void test_sd_reset_to_standstill_or_disabled(void **state)
{
    (void)state;
    power_on();
    home();
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = st.s_act};
    bus();
    MC_BR_MoveCyclicPosition(&m);
    m.CyclicPosition += 2.0 * params.speed_max * T;
    bus();
    MC_BR_MoveCyclicPosition(&m);
    assert_int_equal(ax.state, MC_STATE_ERRORSTOP);
    MC_Reset_typ r = {.Axis = &ax, .Execute = 1};
    for (int k = 0; k < 20 && !r.Done; k++) {
        bus();
        MC_Reset(&r);
    }
    assert_true(r.Done);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    assert_true(cmd.control & DRIVE_CTRL_ENABLE);

    fake_drive_fault(&drv, DRIVE_ERR_LAG, 0);
    bus();
    bus();
    r = (MC_Reset_typ){.Axis = &ax, .Execute = 1};
    for (int k = 0; k < 20 && !r.Done; k++) {
        bus();
        MC_Reset(&r);
    }
    assert_true(r.Done);
    assert_int_equal(ax.state, MC_STATE_DISABLED);
}

/* MC_Reset waits for rest: an axis error at 200 rad/s with the drive on ramps at stop_decel
 * 1000 rad/s^2 for 0.2 s, longer than power_timeout_s (0.1 s). MC_Reset pressed at once is
 * Busy through the ramp and Done after it, 0.2 s + the 3 cycles of its round trip; no 1014
 * (there is no drive fault). 1014 is for a drive that keeps its fault (test_mc_blocks). */
static void test_sd_reset_waits_for_rest(void **state)
{
    (void)state;
    power_on();
    home();
    MC_BR_MoveCyclicPosition_typ m = move_at(200.0, 100);
    m.CyclicPosition += 2.0 * params.speed_max * T;
    bus();
    MC_BR_MoveCyclicPosition(&m);
    assert_int_equal(ax.error_id, MC_ERR_SET_STEP);
    MC_Reset_typ r = {.Axis = &ax, .Execute = 1};
    MC_Reset(&r);
    int k = 0;
    while (!r.Done && !r.Error && k < 2000) {
        assert_true(r.Busy);
        assert_int_equal(ax.state, MC_STATE_ERRORSTOP);
        bus();
        MC_Reset(&r);
        k++;
    }
    assert_false(r.Error);
    assert_true(r.Done);
    double ramp_s = 200.0 / params.stop_decel;
    assert_true(fabs(k * T - ramp_s) <= 5 * T);   /* the ramp's cycle rounding + round trip */
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    assert_true(fabs(ax.v_cmd) == 0.0);
}

/* The cyclic move's end ramp (its Enable fell) is Stopping without an MC_Stop (a documented
 * choice): a move or MC_Home in it is refused with 1019, whose text names the ramp, not
 * MC_Stop; MC_Stop may take the ramp over; the ramp ends in Standstill by itself. */
static void test_sd_end_ramp_refusal_names_the_ramp(void **state)
{
    (void)state;
    power_on();
    home();
    MC_BR_MoveCyclicPosition_typ m = move_at(200.0, 100);
    m.Enable = 0;
    bus();
    MC_BR_MoveCyclicPosition(&m);
    assert_int_equal(ax.state, MC_STATE_STOPPING);
    MC_BR_MoveCyclicPosition_typ m2 = {.Axis = &ax, .Enable = 1, .CyclicPosition = st.s_act};
    MC_BR_MoveCyclicPosition(&m2);
    MC_Home_typ h = {.Axis = &ax, .Execute = 1};
    MC_Home(&h);
    assert_int_equal(m2.ErrorID, MC_ERR_END_RAMP);
    assert_int_equal(h.ErrorID, MC_ERR_END_RAMP);
    assert_null(strstr(mc_error_text(MC_ERR_END_RAMP), "MC_Stop"));
    assert_non_null(strstr(mc_error_text(MC_ERR_END_RAMP), "cyclic move"));
    /* the ramp: 200 rad/s at 1000 rad/s^2 = 0.2 s, then Standstill without any MC_Stop */
    int k = 0;
    while (ax.state == MC_STATE_STOPPING && k < 2000) {
        bus();
        k++;
    }
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    assert_true(fabs(k * T - 200.0 / params.stop_decel) <= 2 * T);
    /* MC_Stop takes over an end ramp: then Stopping is its own (1005) */
    m = move_at(200.0, 100);
    m.Enable = 0;
    bus();
    MC_BR_MoveCyclicPosition(&m);
    MC_Stop_typ s = {.Axis = &ax, .Execute = 1, .Deceleration = 20000.0};
    MC_Stop(&s);
    assert_true(s.Busy && !s.Error);
    m2 = (MC_BR_MoveCyclicPosition_typ){.Axis = &ax, .Enable = 1, .CyclicPosition = st.s_act};
    MC_BR_MoveCyclicPosition(&m2);
    assert_int_equal(m2.ErrorID, MC_ERR_STOPPING);
}

/* --- Execute blocks --- */

/* An Execute block starts on the rising edge only: Execute already high while the command was
 * refused does not start it when the refusal's cause goes; a new edge does. */
static void test_ex_starts_on_rising_edge_only(void **state)
{
    (void)state;
    MC_Home_typ h = {.Axis = &ax, .Execute = 1};
    bus();
    MC_Home(&h);
    assert_int_equal(h.ErrorID, MC_ERR_NOT_POWERED);
    power_on();
    for (int k = 0; k < 5; k++) {
        bus();
        MC_Home(&h);
        assert_false(h.Busy);
        assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    }
    h.Execute = 0;
    MC_Home(&h);
    h.Execute = 1;
    bus();
    MC_Home(&h);
    assert_true(h.Busy);
}

/* Inputs are taken at the rising edge: MC_Home's Position edited while Busy changes nothing
 * (the drive homes to the latched 0 rad, Done); MC_Stop's Deceleration edited mid-ramp keeps
 * the latched 20000 rad/s^2 (100 rad/s to rest in 13 cycles: 100 / (20000 x 0.4 ms) = 12.5);
 * MC_BR_WriteParID's Value edited while Busy is not what the drive gets. */
static void test_ex_inputs_latched_at_rising_edge(void **state)
{
    (void)state;
    power_on();
    MC_Home_typ h = {.Axis = &ax, .Execute = 1, .Position = 0.0};
    bus();
    MC_Home(&h);
    assert_true(h.Busy);
    h.Position = 5.0;
    h.HomingMode = 99;
    for (int k = 0; k < 500 && h.Busy; k++) {
        bus();
        MC_Home(&h);
    }
    assert_true(h.Done && !h.Error);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    assert_true(fabs(st.s_act - 0.0) <= params.home_tolerance);
    assert_true(cmd.home_position == 0.0);

    move_at(100.0, 20);
    MC_Stop_typ s = {.Axis = &ax, .Execute = 1, .Deceleration = 20000.0};
    bus();
    MC_Stop(&s);
    s.Deceleration = 1000.0;
    int cycles = 1;
    while (s.Busy && cycles < 1000) {
        bus();
        MC_Stop(&s);
        cycles++;
    }
    assert_true(s.Done);
    assert_int_equal(cycles, 13);

    MC_BR_WriteParID_typ w = {.Axis = &ax, .Execute = 1, .ParID = DRIVE_PAR_FF_INERTIA,
                              .Value = 5.2e-4};
    MC_BR_WriteParID(&w);
    w.Value = 9.0;
    w.ParID = DRIVE_PAR_FF_KV_TORQUE;
    while (w.Busy) {
        bus();
        MC_BR_WriteParID(&w);
    }
    assert_true(w.Done);
    assert_true(drv.par[DRIVE_PAR_FF_INERTIA] == 5.2e-4);
    assert_true(drv.par[DRIVE_PAR_FF_KV_TORQUE] == 0.0);
}

/* Done / Error stay while Execute is high and go the call it is low. */
static void test_ex_outputs_held_until_execute_falls(void **state)
{
    (void)state;
    power_on();
    MC_Home_typ h = {.Axis = &ax, .Execute = 1};
    for (int k = 0; k < 20; k++) {
        bus();
        MC_Home(&h);
    }
    assert_true(h.Done);
    h.Execute = 0;
    MC_Home(&h);
    assert_false(h.Done);
    MC_Stop_typ s = {.Axis = &ax, .Execute = 1, .Deceleration = -1.0};
    for (int k = 0; k < 5; k++) {
        MC_Stop(&s);
        assert_true(s.Error);
        assert_int_equal(s.ErrorID, MC_ERR_BAD_INPUT);
    }
    s.Execute = 0;
    MC_Stop(&s);
    assert_false(s.Error);
    assert_int_equal(s.ErrorID, 0);
}

/* Execute falling while Busy: the command goes on, its Done (or Error / CommandAborted) shows
 * for one call. MC_Home, and MC_Stop whose ramp ends after Execute fell (Done, Standstill). */
static void test_ex_output_one_call_if_execute_fell_while_busy(void **state)
{
    (void)state;
    power_on();
    MC_Home_typ h = {.Axis = &ax, .Execute = 1};
    bus();
    MC_Home(&h);
    h.Execute = 0;
    int done_calls = 0;
    for (int k = 0; k < 20; k++) {
        bus();
        MC_Home(&h);
        done_calls += h.Done;
    }
    assert_int_equal(done_calls, 1);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);

    move_at(100.0, 20);
    MC_Stop_typ s = {.Axis = &ax, .Execute = 1, .Deceleration = 20000.0};
    bus();
    MC_Stop(&s);
    s.Execute = 0;
    done_calls = 0;
    int aborted = 0;
    for (int k = 0; k < 40; k++) {
        bus();
        MC_Stop(&s);
        done_calls += s.Done;
        aborted += s.CommandAborted;
    }
    assert_int_equal(done_calls, 1);
    assert_int_equal(aborted, 0);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
}

/* Busy, Done, Error, CommandAborted are mutually exclusive in every call: MC_Home, MC_Stop and
 * MC_Reset through a homing, a stop, an error and its reset. */
static void test_ex_outputs_mutually_exclusive(void **state)
{
    (void)state;
    MC_Power_typ p = power_on();
    MC_Home_typ h = {.Axis = &ax, .Execute = 1};
    MC_Stop_typ s = {.Axis = &ax};
    MC_Reset_typ r = {.Axis = &ax};
    for (int k = 0; k < 400; k++) {
        bus();
        MC_Power(&p);
        h.Execute = k < 10;
        s.Execute = k >= 20 && k < 60;
        if (k == 100)
            fake_drive_fault(&drv, DRIVE_ERR_LAG, 0);
        r.Execute = k >= 110 && k < 130;
        MC_Home(&h);
        MC_Stop(&s);
        MC_Reset(&r);
        exclusive(h.Done, h.Busy, h.Error, h.CommandAborted);
        exclusive(s.Done, s.Busy, s.Error, s.CommandAborted);
        exclusive(r.Done, r.Busy, r.Error, 0);
    }
    assert_int_equal(ax.state, MC_STATE_DISABLED);
}

/* A later motion command aborts an earlier one (CommandAborted): MC_Stop aborts MC_Home and the
 * cyclic move. An aborted homing leaves the axis unhomed though the drive took the request
 * (its counter is set): a cyclic move is refused with 1006 until an MC_Home is Done. */
static void test_ex_aborted_homing_leaves_axis_unhomed(void **state)
{
    (void)state;
    power_on();
    MC_Home_typ h = {.Axis = &ax, .Execute = 1};
    MC_Stop_typ s = {.Axis = &ax, .Execute = 0};
    bus();
    MC_Home(&h);
    bus();                      /* the drive takes SET_HOME in this step */
    MC_Home(&h);
    s.Execute = 1;
    MC_Stop(&s);
    bus();
    MC_Home(&h);
    MC_Stop(&s);
    assert_true(h.CommandAborted && !h.Done && !h.Busy);
    assert_true(drv.homed);     /* the request had reached the drive */
    for (int k = 0; k < 5; k++) {
        bus();
        MC_Stop(&s);
    }
    assert_true(st.status & DRIVE_ST_HOMED);
    assert_false(mc_axis_homed(&ax));
    s.Execute = 0;
    bus();
    MC_Stop(&s);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = st.s_act};
    MC_BR_MoveCyclicPosition(&m);
    assert_int_equal(m.ErrorID, MC_ERR_NOT_HOMED);
    m.Enable = 0;
    MC_BR_MoveCyclicPosition(&m);
    home();
    assert_true(mc_axis_homed(&ax));
    m.Enable = 1;
    m.CyclicPosition = st.s_act;
    bus();
    MC_BR_MoveCyclicPosition(&m);
    assert_true(m.Active);
    s.Execute = 1;
    bus();
    MC_Stop(&s);
    MC_BR_MoveCyclicPosition(&m);
    assert_true(m.CommandAborted && !m.Active);
}

/* A Done command stays Done until Execute falls: a held MC_Stop is not turned into
 * CommandAborted by a later error (the stop had completed; the error ends the hold). */
static void test_ex_done_not_revoked_by_later_error(void **state)
{
    (void)state;
    power_on();
    MC_Stop_typ s = {.Axis = &ax, .Execute = 1};
    for (int k = 0; k < 10; k++) {
        bus();
        MC_Stop(&s);
    }
    assert_true(s.Done);
    fake_drive_fault(&drv, DRIVE_ERR_LAG, 0);
    for (int k = 0; k < 5; k++) {
        bus();
        MC_Stop(&s);
        assert_true(s.Done && !s.CommandAborted);
    }
    assert_int_equal(ax.state, MC_STATE_ERRORSTOP);
    s.Execute = 0;
    MC_Stop(&s);
    assert_false(s.Done);
    assert_int_equal(ax.state, MC_STATE_ERRORSTOP);   /* releasing it resets nothing */
}

/* A second MC_Stop while one has the axis is refused (1005) and the first keeps it (CODESYS's
 * reading); after the first is released, the second's new edge stops the axis. */
static void test_ex_second_stop_refused_while_first_holds(void **state)
{
    (void)state;
    power_on();
    MC_Stop_typ s1 = {.Axis = &ax, .Execute = 1}, s2 = {.Axis = &ax, .Execute = 1};
    for (int k = 0; k < 10; k++) {
        bus();
        MC_Stop(&s1);
    }
    assert_true(s1.Done);
    MC_Stop(&s2);
    assert_true(s2.Error);
    assert_int_equal(s2.ErrorID, MC_ERR_STOPPING);
    bus();
    MC_Stop(&s1);
    assert_true(s1.Done && !s1.CommandAborted);
    s1.Execute = 0;
    bus();
    MC_Stop(&s1);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    s2.Execute = 0;
    MC_Stop(&s2);
    s2.Execute = 1;
    MC_Stop(&s2);
    assert_true(s2.Done && !s2.Error);   /* at rest: Done in the call of its edge */
    assert_int_equal(ax.state, MC_STATE_STOPPING);
}

/* A refused command changes nothing: the axis state, the set position and the drive's command
 * stay as they were (Home in motion, a cyclic move with a jump, MC_Stop with a bad input). */
static void test_ex_refusal_changes_nothing(void **state)
{
    (void)state;
    power_on();
    home();
    MC_BR_MoveCyclicPosition_typ far = {.Axis = &ax, .Enable = 1,
                                        .CyclicPosition = st.s_act + 2.0 * params.jump_max};
    DriveCommand before = cmd;
    MC_BR_MoveCyclicPosition(&far);
    MC_Stop_typ s = {.Axis = &ax, .Execute = 1, .Deceleration = NAN};
    MC_Stop(&s);
    MC_Home_typ h = {.Axis = &ax, .Execute = 1, .BufferMode = mcBUFFERED};
    MC_Home(&h);
    assert_int_equal(far.ErrorID, MC_ERR_JUMP);
    assert_int_equal(s.ErrorID, MC_ERR_BAD_INPUT);
    assert_int_equal(h.ErrorID, MC_ERR_BUFFER_MODE);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    assert_int_equal(ax.error_id, 0);
    assert_memory_equal(&before, &cmd, sizeof cmd);
}

/* --- Enable blocks --- */

/* An Enable block works while Enable is high (Busy, Valid for a current value) and drops its
 * outputs when it falls: the read blocks. */
static void test_en_valid_busy_while_enabled(void **state)
{
    (void)state;
    MC_ReadActualPosition_typ rp = {.Axis = &ax, .Enable = 1};
    MC_ReadStatus_typ rs = {.Axis = &ax, .Enable = 1};
    bus();
    MC_ReadActualPosition(&rp);
    MC_ReadStatus(&rs);
    assert_true(rp.Busy && rp.Valid && rp.Position == 0.002);
    assert_true(rs.Busy && rs.Valid && rs.Disabled && !rs.Standstill);
    rp.Enable = rs.Enable = 0;
    MC_ReadActualPosition(&rp);
    MC_ReadStatus(&rs);
    assert_false(rp.Busy || rp.Valid || rs.Busy || rs.Valid);
}

/* An Enable block's Error stays until Enable falls, even when its cause goes: the cyclic move
 * refused on a Disabled axis does not start once the axis is powered and homed; Enable
 * 0 -> 1 starts it. */
static void test_en_error_kept_until_enable_falls(void **state)
{
    (void)state;
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = st.s_act};
    bus();
    MC_BR_MoveCyclicPosition(&m);
    assert_int_equal(m.ErrorID, MC_ERR_NOT_POWERED);
    power_on();
    home();
    m.CyclicPosition = st.s_act;
    for (int k = 0; k < 5; k++) {
        bus();
        MC_BR_MoveCyclicPosition(&m);
        assert_true(m.Error && !m.Active);
    }
    m.Enable = 0;
    MC_BR_MoveCyclicPosition(&m);
    assert_false(m.Error);
    m.Enable = 1;
    bus();
    MC_BR_MoveCyclicPosition(&m);
    assert_true(m.Active);
}

/* MC_Power's Status follows the drive (enabled with open brake), Busy until then, and a
 * drive that never reports enabled is Error 1012 after power_timeout_s (0.1 s = 250 cycles). */
static void test_en_power_status_follows_drive(void **state)
{
    (void)state;
    MC_Power_typ p = {.Axis = &ax, .Enable = 1};
    drv.off = 1;   /* the drive does not switch on (e.g. STO) */
    int k = 0;
    while (!p.Error && k < 1000) {
        bus();
        MC_Power(&p);
        assert_false(p.Status);
        if (!p.Error)
            assert_true(p.Busy);
        k++;
    }
    assert_int_equal(p.ErrorID, MC_ERR_POWER_TIMEOUT);
    assert_true(fabs(k * T - params.power_timeout_s) <= 2 * T);
    assert_int_equal(ax.state, MC_STATE_DISABLED);
}

/* MC_Power after an error (a documented choice, docs/plcopen.md): with Enable held high through
 * a drive fault and MC_Reset, the axis stays Disabled and MC_Power keeps its Error; Enable
 * 0 -> 1 powers it again (Standstill in 3 cycles). Part 1's level reading (CODESYS) would
 * re-power at once; this application checks thesis 8.3's start rules on that edge. */
static void test_en_power_needs_new_edge_after_error(void **state)
{
    (void)state;
    MC_Power_typ p = power_on();
    fake_drive_fault(&drv, DRIVE_ERR_LAG, 0);
    MC_Reset_typ r = {.Axis = &ax, .Execute = 0};
    for (int k = 0; k < 20; k++) {
        bus();
        MC_Power(&p);
        r.Execute = k >= 5;
        MC_Reset(&r);
    }
    assert_true(r.Done);
    for (int k = 0; k < 50; k++) {
        bus();
        MC_Power(&p);
        assert_true(p.Error && !p.Status);
        assert_int_equal(p.ErrorID, MC_ERR_DRIVE_FAULT);
        assert_false(cmd.control & DRIVE_CTRL_ENABLE);
    }
    assert_int_equal(ax.state, MC_STATE_DISABLED);
    p.Enable = 0;
    MC_Power(&p);
    p.Enable = 1;
    int k = 0;
    while (!p.Status && k < 10) {
        bus();
        MC_Power(&p);
        k++;
    }
    assert_int_equal(k, 1 + (int)MC_ROUND_TRIP_CYCLES);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
}

/* --- buffer modes --- */

/* Only mcABORTING: MC_Home with mcBUFFERED or a blending mode is refused with 1020 (the axis
 * unchanged); mcABORTING (0, the default) homes; MC_Stop aborts the motion at once. */
static void test_bm_only_aborting(void **state)
{
    (void)state;
    power_on();
    const int32_t modes[] = {mcBUFFERED, mcBLENDING_LOW, mcBLENDING_PREVIOUS, mcBLENDING_NEXT,
                             mcBLENDING_HIGH, -1};
    for (size_t i = 0; i < sizeof modes / sizeof modes[0]; i++) {
        MC_Home_typ h = {.Axis = &ax, .Execute = 1, .BufferMode = modes[i]};
        bus();
        MC_Home(&h);
        assert_true(h.Error);
        assert_int_equal(h.ErrorID, MC_ERR_BUFFER_MODE);
        assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    }
    MC_Home_typ h = {.Axis = &ax, .Execute = 1, .BufferMode = mcABORTING};
    bus();
    MC_Home(&h);
    assert_true(h.Busy);
}

/* --- error handling --- */

/* The first axis error is the one reported until MC_Reset (a later one does not overwrite it),
 * with its text; a block's refusal is the block's Error only, not an axis error. */
static void test_er_first_axis_error_kept_block_errors_local(void **state)
{
    (void)state;
    power_on();
    MC_Home_typ h = {.Axis = &ax, .Execute = 1, .HomingMode = 7};
    MC_Home(&h);
    assert_int_equal(h.ErrorID, MC_ERR_BAD_INPUT);
    assert_int_equal(ax.error_id, 0);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    home();
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = st.s_act};
    bus();
    MC_BR_MoveCyclicPosition(&m);
    m.CyclicPosition = params.s_max + 1.0;
    MC_BR_MoveCyclicPosition(&m);
    assert_int_equal(ax.error_id, MC_ERR_LIMIT);
    fake_drive_fault(&drv, DRIVE_ERR_LAG, 0);
    bus();
    bus();
    assert_int_equal(ax.error_id, MC_ERR_LIMIT);
    MC_ReadAxisError_typ e = {.Axis = &ax, .Enable = 1};
    MC_ReadAxisError(&e);
    assert_int_equal(e.AxisErrorID, MC_ERR_LIMIT);
    assert_string_equal(e.ErrorText, "set position outside the arm limits");
}

/* Every ErrorID has its own text; the refusal texts name the cause (1005 MC_Stop, 1019 the
 * cyclic move's ramp, 1014 the drive's fault, 1020 the buffer mode). */
static void test_er_texts_name_the_cause(void **state)
{
    (void)state;
    assert_non_null(strstr(mc_error_text(MC_ERR_STOPPING), "MC_Stop"));
    assert_non_null(strstr(mc_error_text(MC_ERR_END_RAMP), "ramping"));
    assert_non_null(strstr(mc_error_text(MC_ERR_RESET_FAILED), "fault"));
    assert_non_null(strstr(mc_error_text(MC_ERR_BUFFER_MODE), "mcABORTING"));
    assert_string_not_equal(mc_error_text(MC_ERR_END_RAMP), mc_error_text(MC_ERR_STOPPING));
    assert_string_equal(mc_error_text(9999), "unknown error");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_sd_disabled_to_standstill_on_power, setup),
        cmocka_unit_test_setup(test_sd_power_off_to_disabled_errorstop_stays, setup),
        cmocka_unit_test_setup(test_sd_homing_only_from_standstill, setup),
        cmocka_unit_test_setup(test_sd_synchronized_from_standstill, setup),
        cmocka_unit_test_setup(test_sd_stop_from_every_powered_state, setup),
        cmocka_unit_test_setup(test_sd_stopping_refuses_motion, setup),
        cmocka_unit_test_setup(test_sd_error_in_any_state_to_errorstop, setup),
        cmocka_unit_test_setup(test_sd_errorstop_refuses_until_reset, setup),
        cmocka_unit_test_setup(test_sd_reset_to_standstill_or_disabled, setup),
        cmocka_unit_test_setup(test_sd_reset_waits_for_rest, setup),
        cmocka_unit_test_setup(test_sd_end_ramp_refusal_names_the_ramp, setup),
        cmocka_unit_test_setup(test_ex_starts_on_rising_edge_only, setup),
        cmocka_unit_test_setup(test_ex_inputs_latched_at_rising_edge, setup),
        cmocka_unit_test_setup(test_ex_outputs_held_until_execute_falls, setup),
        cmocka_unit_test_setup(test_ex_output_one_call_if_execute_fell_while_busy, setup),
        cmocka_unit_test_setup(test_ex_outputs_mutually_exclusive, setup),
        cmocka_unit_test_setup(test_ex_aborted_homing_leaves_axis_unhomed, setup),
        cmocka_unit_test_setup(test_ex_done_not_revoked_by_later_error, setup),
        cmocka_unit_test_setup(test_ex_second_stop_refused_while_first_holds, setup),
        cmocka_unit_test_setup(test_ex_refusal_changes_nothing, setup),
        cmocka_unit_test_setup(test_en_valid_busy_while_enabled, setup),
        cmocka_unit_test_setup(test_en_error_kept_until_enable_falls, setup),
        cmocka_unit_test_setup(test_en_power_status_follows_drive, setup),
        cmocka_unit_test_setup(test_en_power_needs_new_edge_after_error, setup),
        cmocka_unit_test_setup(test_bm_only_aborting, setup),
        cmocka_unit_test_setup(test_er_first_axis_error_kept_block_errors_local, setup),
        cmocka_unit_test(test_er_texts_name_the_cause),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
