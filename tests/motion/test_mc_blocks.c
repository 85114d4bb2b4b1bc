/* test_mc_blocks.c -- the PLCopen blocks of tasks/motion/ on plain structs, cycle by cycle,
 * against the fake drive of fake_drive.h (one bus cycle of delay each way): outputs over
 * time (Busy / Done / Active / Error), the state diagram's transitions and refusals, drive
 * faults -> ErrorStop with the message, stop ramps, recovery without a jump. */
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

static void test_power_busy_then_status(void **state)
{
    (void)state;
    MC_Power_typ p = {.Axis = &ax, .Enable = 1};
    assert_int_equal(ax.state, MC_STATE_DISABLED);
    /* cycle 1 hands ENABLE over; the drive enables in step 2; its status arrives in cycle 3 */
    for (int k = 1; k <= 2; k++) {
        bus();
        MC_Power(&p);
        assert_true(p.Busy);
        assert_false(p.Status);
        assert_int_equal(ax.state, MC_STATE_DISABLED);
    }
    bus();
    MC_Power(&p);
    assert_true(p.Status);
    assert_false(p.Busy);
    assert_false(p.Error);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    assert_true(cmd.control & DRIVE_CTRL_ENABLE);
    assert_true(cmd.control & DRIVE_CTRL_BRAKE_RELEASE);
    /* the set position starts from the actual one: the drive held the motor where it was */
    assert_true(cmd.s_set == st.s_act);
    p.Enable = 0;
    bus();
    MC_Power(&p);
    assert_false(p.Status);
    assert_int_equal(ax.state, MC_STATE_DISABLED);
    assert_false(cmd.control & (DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE));
}

static void test_power_refused_on_a_faulted_drive(void **state)
{
    (void)state;
    fake_drive_fault(&drv, DRIVE_ERR_ENCODER, 1);
    bus();
    bus();   /* the fault is on the bus now */
    MC_Power_typ p = {.Axis = &ax, .Enable = 1};
    MC_Power(&p);
    assert_true(p.Error);
    assert_false(cmd.control & DRIVE_CTRL_ENABLE);   /* nothing moves */
}

static void test_home_on_unpowered_axis_is_refused(void **state)
{
    (void)state;
    MC_Home_typ h = {.Axis = &ax, .Execute = 1, .Position = 0.0};
    bus();
    MC_Home(&h);
    assert_true(h.Error);
    assert_int_equal(h.ErrorID, MC_ERR_NOT_POWERED);
    assert_false(h.Busy);
    assert_int_equal(ax.state, MC_STATE_DISABLED);
    assert_false(cmd.control & DRIVE_CTRL_SET_HOME);
    bus();
    MC_Home(&h);
    assert_true(h.Error);          /* shown while Execute is high */
    h.Execute = 0;
    bus();
    MC_Home(&h);
    assert_false(h.Error);         /* cleared when it falls */
    assert_int_equal(h.ErrorID, 0);
}

static void test_home_busy_then_done(void **state)
{
    (void)state;
    power_on();
    MC_Home_typ h = {.Axis = &ax, .Execute = 1, .Position = 0.5};
    bus();
    MC_Home(&h);
    assert_true(h.Busy && h.Active);
    assert_int_equal(ax.state, MC_STATE_HOMING);
    assert_true(cmd.control & DRIVE_CTRL_SET_HOME);
    /* the edge acts in the next step, the homed status arrives the cycle after */
    bus();
    MC_Home(&h);
    assert_true(h.Busy);
    bus();
    MC_Home(&h);
    assert_true(h.Done);
    assert_false(h.Busy || h.Active || h.Error);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    assert_false(cmd.control & DRIVE_CTRL_SET_HOME);
    assert_true(fabs(st.s_act - 0.5) < 1e-12);   /* counter set: exact up to rounding */
    assert_true(cmd.s_set == 0.5);
    /* a second Execute while Homing would be refused; in Standstill it homes again */
    h.Execute = 0;
    bus();
    MC_Home(&h);
    assert_false(h.Done);
}

static void test_cyclic_move_needs_power_homing_and_no_jump(void **state)
{
    (void)state;
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = 0.0};
    bus();
    MC_BR_MoveCyclicPosition(&m);
    assert_int_equal(m.ErrorID, MC_ERR_NOT_POWERED);
    m.Enable = 0;
    MC_BR_MoveCyclicPosition(&m);
    power_on();
    m.Enable = 1;
    bus();
    MC_BR_MoveCyclicPosition(&m);
    assert_int_equal(m.ErrorID, MC_ERR_NOT_HOMED);
    m.Enable = 0;
    MC_BR_MoveCyclicPosition(&m);
    home();
    /* a set position farther than one cycle at full speed from the actual: refused */
    m.Enable = 1;
    m.CyclicPosition = st.s_act + 2.0 * params.jump_max;
    bus();
    MC_BR_MoveCyclicPosition(&m);
    assert_int_equal(m.ErrorID, MC_ERR_JUMP);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    assert_true(cmd.s_set == 0.0);   /* nothing moved */
    m.Enable = 0;
    MC_BR_MoveCyclicPosition(&m);
    m.Enable = 1;
    m.CyclicPosition = 0.01;
    bus();
    MC_BR_MoveCyclicPosition(&m);
    assert_true(m.Active && m.Busy && !m.Error);
    assert_int_equal(ax.state, MC_STATE_SYNCHRONIZED_MOTION);
    assert_true(cmd.s_set == 0.01);
}

static void test_set_step_over_speed_limit_is_errorstop(void **state)
{
    (void)state;
    power_on();
    home();
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = 0.0};
    bus();
    MC_BR_MoveCyclicPosition(&m);
    assert_true(m.Active);
    m.CyclicPosition = 1.01 * params.speed_max * T;   /* 1 % over 628 rad/s for one cycle */
    bus();
    MC_BR_MoveCyclicPosition(&m);
    assert_true(m.Error);
    assert_int_equal(m.ErrorID, MC_ERR_SET_STEP);
    assert_int_equal(ax.state, MC_STATE_ERRORSTOP);
    assert_int_equal(ax.error_id, MC_ERR_SET_STEP);
    assert_true(cmd.s_set == 0.0);   /* the step was not sent */
}

/* MC_Stop during a cyclic move at 100 rad/s: Stopping, the set speed falls by decel * T
 * per cycle (to the rounding of the set positions), Done at rest, moves refused while
 * Execute is high, Standstill after it falls. */
static void test_stop_ramps_to_standstill(void **state)
{
    (void)state;
    power_on();
    home();
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = 0.0};
    for (int k = 0; k < 20; k++) {
        bus();
        m.CyclicPosition = 100.0 * T * k;
        MC_BR_MoveCyclicPosition(&m);
        assert_true(m.Active);
    }
    MC_Stop_typ s = {.Axis = &ax, .Execute = 1, .Deceleration = 20000.0};
    bus();
    MC_Stop(&s);
    MC_BR_MoveCyclicPosition(&m);
    assert_true(m.CommandAborted);
    assert_false(m.Active);
    assert_true(s.Busy);
    assert_int_equal(ax.state, MC_STATE_STOPPING);
    /* 100 rad/s at 20000 rad/s^2: the set speed falls by 8 rad/s per cycle, the first
     * step in the stop cycle itself: 92, 84, ..., 4, then 0 (12.5 cycles = 5 ms). The
     * speeds are differences of set positions ~1 rad apart: rounding ~1e-12 rad/s. */
    int cycles = 1;
    double s_prev = cmd.s_set, v_expect = 92.0;
    while (s.Busy && cycles < 100) {
        bus();
        MC_Stop(&s);
        double v = (cmd.s_set - s_prev) / T;
        s_prev = cmd.s_set;
        v_expect = v_expect - 8.0 > 0 ? v_expect - 8.0 : 0.0;
        assert_true(fabs(v - v_expect) < 1e-6);
        cycles++;
    }
    assert_true(s.Done);
    assert_int_equal(cycles, 13);
    assert_int_equal(ax.state, MC_STATE_STOPPING);   /* held while Execute is high */
    MC_BR_MoveCyclicPosition_typ m2 = {.Axis = &ax, .Enable = 1, .CyclicPosition = cmd.s_set};
    MC_BR_MoveCyclicPosition(&m2);
    assert_int_equal(m2.ErrorID, MC_ERR_STOPPING);
    s.Execute = 0;
    bus();
    MC_Stop(&s);
    assert_false(s.Done);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
}

static void test_stop_refused_when_disabled(void **state)
{
    (void)state;
    MC_Stop_typ s = {.Axis = &ax, .Execute = 1};
    bus();
    MC_Stop(&s);
    assert_true(s.Error);
    assert_int_equal(s.ErrorID, MC_ERR_NOT_POWERED);
}

/* A lag fault in the drive mid-move: ErrorStop with the drive's message, MC_Power in
 * Error, a move refused until MC_Reset; reset + power again start from the actual
 * position, not from the stale set value. */
static void test_drive_fault_errorstop_reset_recovery(void **state)
{
    (void)state;
    MC_Power_typ p = power_on();
    home();
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = 0.0};
    for (int k = 0; k < 50; k++) {
        bus();
        MC_Power(&p);
        m.CyclicPosition = 50.0 * T * k;
        MC_BR_MoveCyclicPosition(&m);
    }
    double stale = m.CyclicPosition;
    fake_drive_fault(&drv, DRIVE_ERR_LAG, 0);
    drv.pos += 1.0;                 /* the arm ran on while the drive gave up */
    for (int k = 0; k < 3; k++) {
        bus();
        MC_Power(&p);
        MC_BR_MoveCyclicPosition(&m);
    }
    assert_int_equal(ax.state, MC_STATE_ERRORSTOP);
    assert_int_equal(ax.error_id, MC_ERR_DRIVE_FAULT);
    assert_int_equal(ax.drive_error, DRIVE_ERR_LAG);
    assert_string_equal(ax.error_text, "drive fault: lag error over its limit");
    assert_true(p.Error);
    assert_true(m.CommandAborted || m.Error);
    assert_false(cmd.control & DRIVE_CTRL_ENABLE);
    /* a new move: refused in ErrorStop */
    MC_BR_MoveCyclicPosition_typ m2 = {.Axis = &ax, .Enable = 1, .CyclicPosition = stale};
    MC_BR_MoveCyclicPosition(&m2);
    assert_int_equal(m2.ErrorID, MC_ERR_ERRORSTOP);
    MC_Home_typ h = {.Axis = &ax, .Execute = 1};
    MC_Home(&h);
    assert_int_equal(h.ErrorID, MC_ERR_ERRORSTOP);
    /* MC_Reset: FAULT_RESET edge, the fault clears, Disabled (the drive is off) */
    MC_Reset_typ r = {.Axis = &ax, .Execute = 1};
    for (int k = 0; k < 20 && !r.Done; k++) {
        bus();
        MC_Reset(&r);
        assert_false(r.Error);
    }
    assert_true(r.Done);
    assert_int_equal(ax.state, MC_STATE_DISABLED);
    assert_int_equal(ax.error_id, 0);
    /* MC_Power again (a new edge): the set position is the actual one */
    p.Enable = 0;
    MC_Power(&p);
    p.Enable = 1;
    for (int k = 0; k < 10 && !p.Status; k++) {
        bus();
        MC_Power(&p);
    }
    assert_true(p.Status);
    assert_int_equal(ax.state, MC_STATE_STANDSTILL);
    assert_true(fabs(cmd.s_set - st.s_act) < 1e-12);
    assert_true(fabs(cmd.s_set - stale) > 0.5);     /* not the stale set value */
    /* the old request, still enabled, is refused as a jump; it never moved the axis */
    m.Enable = 0;
    MC_BR_MoveCyclicPosition(&m);
    m.Enable = 1;
    m.CyclicPosition = stale;
    bus();
    MC_BR_MoveCyclicPosition(&m);
    assert_int_equal(m.ErrorID, MC_ERR_JUMP);
    assert_true(fabs(cmd.s_set - st.s_act) < 1e-12);
}

static void test_reset_fails_while_fault_cause_persists(void **state)
{
    (void)state;
    power_on();
    fake_drive_fault(&drv, DRIVE_ERR_ENCODER, 1);
    bus();
    bus();
    assert_int_equal(ax.state, MC_STATE_ERRORSTOP);
    assert_string_equal(ax.error_text, "drive fault: resolver fault");
    MC_Reset_typ r = {.Axis = &ax, .Execute = 1};
    for (int k = 0; k < 1000 && !r.Error; k++) {
        bus();
        MC_Reset(&r);
    }
    assert_true(r.Error);
    assert_int_equal(r.ErrorID, MC_ERR_RESET_FAILED);
    assert_int_equal(ax.state, MC_STATE_ERRORSTOP);
}

static void test_drive_disabled_mid_move(void **state)
{
    (void)state;
    power_on();
    home();
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = 0.0};
    for (int k = 0; k < 10; k++) {
        bus();
        m.CyclicPosition = 10.0 * T * k;
        MC_BR_MoveCyclicPosition(&m);
    }
    drv.off = 1;           /* the controller drops out while enabled and moving */
    for (int k = 0; k < 2; k++) {
        bus();
        MC_BR_MoveCyclicPosition(&m);
    }
    assert_int_equal(ax.state, MC_STATE_ERRORSTOP);
    assert_int_equal(ax.error_id, MC_ERR_DRIVE_DISABLED);
    assert_string_equal(ax.error_text, "drive switched off without command");
    assert_true(m.CommandAborted);
    assert_false(cmd.control & DRIVE_CTRL_ENABLE);
}

static void test_cyclic_write_torque_load(void **state)
{
    (void)state;
    MC_BR_CyclicWrite_typ w = {.Axis = &ax, .Enable = 1, .Value = 1.5};
    bus();
    MC_BR_CyclicWrite(&w);
    assert_false(w.Valid);
    assert_true(cmd.torque_load == 0.0);   /* not powered: no feed-forward */
    power_on();
    bus();
    MC_BR_CyclicWrite(&w);
    assert_true(w.Valid);
    assert_true(cmd.torque_load == 1.5);
    bus();
    bus();
    assert_true(st.torque_feed == 1.5);     /* the drive uses it (one cycle each way) */
    w.Value = NAN;
    MC_BR_CyclicWrite(&w);
    assert_true(w.Error);
    assert_int_equal(w.ErrorID, MC_ERR_BAD_INPUT);
    assert_true(cmd.torque_load == 0.0);
    w.Enable = 0;
    MC_BR_CyclicWrite(&w);
    assert_false(w.Error);
    assert_true(cmd.torque_load == 0.0);
}

static void test_read_blocks(void **state)
{
    (void)state;
    MC_ReadStatus_typ rs = {.Axis = &ax, .Enable = 1};
    MC_ReadActualPosition_typ rp = {.Axis = &ax, .Enable = 1};
    MC_BR_ReadCyclicPosition_typ rc = {.Axis = &ax, .Enable = 1};
    MC_ReadActualTorque_typ rt = {.Axis = &ax, .Enable = 1};
    MC_ReadAxisError_typ re = {.Axis = &ax, .Enable = 1};
    bus();
    MC_ReadStatus(&rs);
    assert_true(rs.Valid && rs.Disabled && !rs.Standstill);
    power_on();
    MC_ReadStatus(&rs);
    MC_ReadActualPosition(&rp);
    MC_BR_ReadCyclicPosition(&rc);
    MC_ReadActualTorque(&rt);
    MC_ReadAxisError(&re);
    assert_true(rs.Standstill && !rs.Disabled);
    assert_true(rp.Valid && rp.Position == st.s_act);
    assert_true(rc.Valid && rc.CyclicPosition == st.s_act);
    assert_true(rt.Valid && rt.Torque == st.torque_act);
    assert_true(re.Valid && re.AxisErrorID == 0);
    st.s_act = NAN;   /* a non-finite drive value is not handed on */
    MC_ReadActualPosition(&rp);
    assert_false(rp.Valid);
    assert_true(isfinite(rp.Position));
    MC_Axis unbound;
    memset(&unbound, 0, sizeof unbound);
    MC_ReadStatus_typ ru = {.Axis = &unbound, .Enable = 1};
    MC_ReadStatus(&ru);
    assert_true(ru.Error && !ru.Valid);
    assert_int_equal(ru.ErrorID, MC_ERR_AXIS_INVALID);
    MC_Power_typ pu = {.Axis = &unbound, .Enable = 1};
    MC_Power(&pu);
    assert_int_equal(pu.ErrorID, MC_ERR_AXIS_INVALID);
}

/* A brief torque saturation: the drive warns, the axis keeps moving (no ErrorStop). */
static void test_drive_warning_is_not_an_error(void **state)
{
    (void)state;
    power_on();
    home();
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = 0.0};
    MC_ReadAxisError_typ re = {.Axis = &ax, .Enable = 1};
    bus();
    MC_BR_MoveCyclicPosition(&m);
    st.status |= DRIVE_ST_WARNING | DRIVE_ST_TORQUE_LIMIT;   /* as the bus delivered it */
    mc_axis_update(&ax);
    MC_BR_MoveCyclicPosition(&m);
    MC_ReadAxisError(&re);
    assert_true(re.Warning);
    assert_int_equal(re.AxisErrorID, 0);
    assert_true(m.Active);
    assert_int_equal(ax.state, MC_STATE_SYNCHRONIZED_MOTION);
}

/* Home while moving is refused (the axis keeps moving); Reset outside ErrorStop is Done
 * at once and changes nothing. */
static void test_home_while_moving_and_idle_reset(void **state)
{
    (void)state;
    power_on();
    home();
    MC_BR_MoveCyclicPosition_typ m = {.Axis = &ax, .Enable = 1, .CyclicPosition = 0.0};
    bus();
    MC_BR_MoveCyclicPosition(&m);
    MC_Home_typ h = {.Axis = &ax, .Execute = 1};
    MC_Home(&h);
    assert_int_equal(h.ErrorID, MC_ERR_STATE);
    assert_true(m.Active);
    MC_Reset_typ r = {.Axis = &ax, .Execute = 1};
    MC_Reset(&r);
    assert_true(r.Done && !r.Busy && !r.Error);
    assert_int_equal(ax.state, MC_STATE_SYNCHRONIZED_MOTION);
}

/* MC_BR_WriteParID over the parameter channel: the request goes out with the cycle of the edge,
 * the drive takes it in the next bus step and its answer arrives one step later (Busy for 2
 * cycles, Done in the 2nd with the read-back); on a Disabled axis too. A refusal is Error
 * MC_ERR_PARID_REFUSED with the drive's result and the value that stays; a second block's edge
 * while one is in flight is refused (MC_ERR_STATE); a silent drive is MC_ERR_PARID_TIMEOUT after
 * MC_PARID_TIMEOUT_S; a non-finite value never leaves the PLC (MC_ERR_BAD_INPUT). */
static void test_write_parid(void **state)
{
    (void)state;
    MC_BR_WriteParID_typ w = {.Axis = &ax, .Execute = 1, .ParID = DRIVE_PAR_FF_INERTIA,
                              .Value = 5.2e-4};
    assert_int_equal(ax.state, MC_STATE_DISABLED);
    MC_BR_WriteParID(&w);
    assert_true(w.Busy);
    assert_int_equal(cmd.par_id, DRIVE_PAR_FF_INERTIA);
    MC_BR_WriteParID_typ other = {.Axis = &ax, .Execute = 1, .ParID = DRIVE_PAR_FF_TORQUE_POS,
                                  .Value = 0.17};
    MC_BR_WriteParID(&other);
    assert_true(other.Error);
    assert_int_equal(other.ErrorID, MC_ERR_STATE);
    int cycles = 0;
    while (w.Busy && cycles < 10) {
        bus();
        MC_BR_WriteParID(&w);
        cycles++;
    }
    assert_int_equal(cycles, 2);
    assert_true(w.Done && !w.Error);
    assert_true(w.ValueRead == 5.2e-4 && drv.par[DRIVE_PAR_FF_INERTIA] == 5.2e-4);
    w.Execute = 0;
    MC_BR_WriteParID(&w);
    assert_false(w.Done);

    drv.par_refuse = 1;   /* refused: the old value stays and is reported */
    w.Execute = 1;
    w.Value = 1e-3;
    MC_BR_WriteParID(&w);
    for (int k = 0; k < 10 && w.Busy; k++) {
        bus();
        MC_BR_WriteParID(&w);
    }
    assert_true(w.Error);
    assert_int_equal(w.ErrorID, MC_ERR_PARID_REFUSED);
    assert_int_equal(w.DriveResult, DRIVE_PAR_OUT_OF_RANGE);
    assert_true(w.ValueRead == 5.2e-4);
    w.Execute = 0;
    MC_BR_WriteParID(&w);
    drv.par_refuse = 0;

    drv.par_mute = 1;   /* no answer: the timeout */
    w.Execute = 1;
    MC_BR_WriteParID(&w);
    cycles = 0;
    while (w.Busy && cycles < 1000) {
        bus();
        MC_BR_WriteParID(&w);
        cycles++;
    }
    assert_true(w.Error);
    assert_int_equal(w.ErrorID, MC_ERR_PARID_TIMEOUT);
    assert_int_equal(cycles, (int)(MC_PARID_TIMEOUT_S / T + 0.5) + 1);
    w.Execute = 0;
    MC_BR_WriteParID(&w);
    drv.par_mute = 0;

    uint32_t seq = cmd.par_seq;   /* not finite: refused before the frame */
    w.Execute = 1;
    w.Value = NAN;
    MC_BR_WriteParID(&w);
    assert_true(w.Error && !w.Busy);
    assert_int_equal(w.ErrorID, MC_ERR_BAD_INPUT);
    assert_int_equal(cmd.par_seq, seq);
}

/* MC_BR_ReadParID: the drive table's quick-stop deceleration comes back with Done, nothing is
 * written; a write to it is refused as read only; an unknown ParID is MC_ERR_PARID_REFUSED; a
 * read while a write is in flight waits its turn (MC_ERR_STATE); a silent drive times out. */
static void test_read_parid(void **state)
{
    (void)state;
    MC_BR_ReadParID_typ r = {.Axis = &ax, .Execute = 1, .ParID = DRIVE_PAR_QUICKSTOP_DECEL};
    MC_BR_ReadParID(&r);
    assert_true(r.Busy);
    assert_int_equal(cmd.par_id, DRIVE_PAR_QUICKSTOP_DECEL | DRIVE_PAR_READ);
    int cycles = 0;
    while (r.Busy && cycles < 10) {
        bus();
        MC_BR_ReadParID(&r);
        cycles++;
    }
    assert_int_equal(cycles, 2);   /* the bus round trip, as a write */
    assert_true(r.Done && !r.Error);
    assert_true(r.Value == FAKE_DRIVE_QUICKSTOP_DECEL);
    uint32_t writes = drv.par_writes;
    r.Execute = 0;
    MC_BR_ReadParID(&r);
    assert_false(r.Done);

    MC_BR_WriteParID_typ w = {.Axis = &ax, .Execute = 1, .ParID = DRIVE_PAR_QUICKSTOP_DECEL,
                              .Value = 100.0};
    MC_BR_WriteParID(&w);
    r.Execute = 1;   /* the channel is busy with the write */
    MC_BR_ReadParID(&r);
    assert_true(r.Error && !r.Busy);
    assert_int_equal(r.ErrorID, MC_ERR_STATE);
    assert_true(r.Value == FAKE_DRIVE_QUICKSTOP_DECEL);   /* kept */
    r.Execute = 0;
    MC_BR_ReadParID(&r);
    for (int k = 0; k < 10 && w.Busy; k++) {
        bus();
        MC_BR_WriteParID(&w);
    }
    assert_true(w.Error);
    assert_int_equal(w.DriveResult, DRIVE_PAR_READ_ONLY);
    assert_true(w.ValueRead == FAKE_DRIVE_QUICKSTOP_DECEL);
    assert_int_equal(drv.par_writes, writes);

    MC_BR_ReadParID_typ u = {.Axis = &ax, .Execute = 1, .ParID = 77};
    MC_BR_ReadParID(&u);
    for (int k = 0; k < 10 && u.Busy; k++) {
        bus();
        MC_BR_ReadParID(&u);
    }
    assert_true(u.Error);
    assert_int_equal(u.ErrorID, MC_ERR_PARID_REFUSED);
    assert_int_equal(u.DriveResult, DRIVE_PAR_UNKNOWN_ID);

    drv.par_mute = 1;
    MC_BR_ReadParID_typ m = {.Axis = &ax, .Execute = 1, .ParID = DRIVE_PAR_QUICKSTOP_DECEL};
    MC_BR_ReadParID(&m);
    cycles = 0;
    while (m.Busy && cycles < 1000) {
        bus();
        MC_BR_ReadParID(&m);
        cycles++;
    }
    assert_true(m.Error);
    assert_int_equal(m.ErrorID, MC_ERR_PARID_TIMEOUT);
    assert_true(m.Value == 0.0);   /* never read */
    drv.par_mute = 0;
}

static void test_error_texts_are_distinct(void **state)
{
    (void)state;
    static const uint16_t ids[] = {1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010,
                                   1011, 1012, 1013, 1014, 1015, 1016,
                                   1101, 1102, 1103, 1104, 1105};
    for (size_t i = 0; i < sizeof ids / sizeof ids[0]; i++) {
        assert_string_not_equal(mc_error_text(ids[i]), "unknown error");
        for (size_t j = 0; j < i; j++)
            assert_string_not_equal(mc_error_text(ids[i]), mc_error_text(ids[j]));
    }
    assert_string_equal(mc_error_text(999), "unknown error");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_power_busy_then_status, setup),
        cmocka_unit_test_setup(test_power_refused_on_a_faulted_drive, setup),
        cmocka_unit_test_setup(test_home_on_unpowered_axis_is_refused, setup),
        cmocka_unit_test_setup(test_home_busy_then_done, setup),
        cmocka_unit_test_setup(test_cyclic_move_needs_power_homing_and_no_jump, setup),
        cmocka_unit_test_setup(test_set_step_over_speed_limit_is_errorstop, setup),
        cmocka_unit_test_setup(test_stop_ramps_to_standstill, setup),
        cmocka_unit_test_setup(test_stop_refused_when_disabled, setup),
        cmocka_unit_test_setup(test_drive_fault_errorstop_reset_recovery, setup),
        cmocka_unit_test_setup(test_reset_fails_while_fault_cause_persists, setup),
        cmocka_unit_test_setup(test_drive_disabled_mid_move, setup),
        cmocka_unit_test_setup(test_cyclic_write_torque_load, setup),
        cmocka_unit_test_setup(test_read_blocks, setup),
        cmocka_unit_test_setup(test_drive_warning_is_not_an_error, setup),
        cmocka_unit_test_setup(test_home_while_moving_and_idle_reset, setup),
        cmocka_unit_test_setup(test_write_parid, setup),
        cmocka_unit_test_setup(test_read_parid, setup),
        cmocka_unit_test(test_error_texts_are_distinct),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
