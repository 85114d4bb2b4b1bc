/* test_mc_axis.c -- the axis programs under the runtime: AxisConfig + Axis_00..Axis_03
 * (registered by plc_app_register) in class #1, commanded through Axis_0i.request by a test
 * program and read through Axis_0i.state, against four fake drives (fake_drive.h) that the
 * test steps between emulated cycles as the bus would (the I/O driver stand-in: the
 * commands are class-#1 variables of a test program, the statuses external variables
 * written as one transaction per bus cycle). Thesis 8.3's start rules, recovery without a
 * jump, the shared brake, an axis without a drive. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "plc_runtime/plc_app.h"
#include "tasks/axis_interface.h"
#include "tasks/motion/mc_axis.h"
#include "drive/drive_frame_types.h"
#include "tests/motion/fake_drive.h"
#include "tests/plc_runtime/plc_test.h"

#define T 0.0004                 /* s: class #1 cycle = bus cycle */
#define GEAR 22.0                /* MODEL.md GearRatio, axes 1-3 */
#define HOME_TOL (0.01 * GEAR)   /* rad motor: AXIS_HOME_TOLERANCE_ARM x GearRatio */

static const char *const table =
    "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
    "programs = FakeBus, AxisConfig, Commander, Axis_00, Axis_01, Axis_02, Axis_03\n";
static const char *const table_no_bus =
    "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
    "programs = AxisConfig, Commander, Axis_00, Axis_01, Axis_02, Axis_03\n";

static PlcConfig cfg;
static PlcRuntime *rt;
static FakeDrive drv[AXIS_COUNT];
static int pv_cmd[AXIS_COUNT], pv_status[AXIS_COUNT], pv_state[AXIS_COUNT];
static AxisRequest want[AXIS_COUNT];          /* what the Commander writes */
static AxisRequest *request[AXIS_COUNT];
static uint64_t cycle;
static uint32_t max_enable_seen[AXIS_COUNT];  /* OR of every control word a drive received */

static void name_of(char *buf, size_t n, const char *fmt, int i) { snprintf(buf, n, fmt, i); }

/* The I/O driver's part of the bus: the command variables, class #1. */
static int fakebus_init(PlcContext *ctx, void *user)
{
    (void)user;
    for (int i = 0; i < AXIS_COUNT; i++) {
        pv_cmd[i] = plc_pv_declare_typed(ctx, drive_command_pv[i], &drive_command_type, "", 0, NULL);
        if (pv_cmd[i] < 0)
            return -1;
    }
    return 0;
}

/* Main1's stand-in: writes the requests. */
static int commander_init(PlcContext *ctx, void *user)
{
    (void)user;
    char name[PLC_PV_NAME_MAX];
    for (int i = 0; i < AXIS_COUNT; i++) {
        void *p;
        name_of(name, sizeof name, "Axis_0%d.request", i);
        if (plc_pv_edit(ctx, plc_pv_find(ctx, name), &axis_request_type, &p) != 0)
            return -1;
        request[i] = p;
    }
    return 0;
}

static void commander_cyclic(PlcContext *ctx, void *user)
{
    (void)ctx;
    (void)user;
    for (int i = 0; i < AXIS_COUNT; i++)
        *request[i] = want[i];
}

static void start(const char *text, int with_bus, const double pos[AXIS_COUNT])
{
    static const PlcProgram fakebus = {"FakeBus", fakebus_init, NULL, NULL, NULL};
    static const PlcProgram commander = {"Commander", commander_init, commander_cyclic, NULL, NULL};
    char err[PLC_ERR_MAX + 128], name[PLC_PV_NAME_MAX];
    plc_registry_clear();
    assert_int_equal(plc_app_register(), 0);
    assert_int_equal(plc_register_program(&fakebus), 0);
    assert_int_equal(plc_register_program(&commander), 0);
    rt = plc_test_create(&cfg, text, 1, 0);
    memset(want, 0, sizeof want);
    memset(max_enable_seen, 0, sizeof max_enable_seen);
    cycle = 0;
    for (int i = 0; i < AXIS_COUNT; i++) {
        fake_drive_init(&drv[i], pos ? pos[i] : 0.002);
        if (with_bus) {
            pv_status[i] = plc_client_declare(rt, drive_status_pv[i], &drive_status_type, "", 0, &drv[i].out);
            assert_true(pv_status[i] >= 0);
        }
    }
    if (plc_runtime_init(rt, err, sizeof err) != 0)
        fail_msg("init: %s", err);
    for (int i = 0; i < AXIS_COUNT; i++) {
        name_of(name, sizeof name, "Axis_0%d.state", i);
        pv_state[i] = plc_client_find(rt, name);
        assert_true(pv_state[i] >= 0);
    }
}

/* One bus cycle and one class-#1 cycle: the drives take the commands class #1 handed over
 * at its last cycle end and put their statuses on the bus in one transaction. */
static void run_cycles(int n, int with_bus)
{
    for (int k = 0; k < n; k++) {
        if (with_bus) {
            PlcTx tx;
            assert_int_equal(plc_client_begin(rt, &tx), PLC_OK);
            for (int i = 0; i < AXIS_COUNT; i++) {
                DriveCommand c;
                DriveStatus s;
                assert_int_equal(plc_client_read(rt, pv_cmd[i], &drive_command_type, &c), 0);
                max_enable_seen[i] |= c.control;
                fake_drive_step(&drv[i], &c, &s, T);
                assert_int_equal(plc_client_tx_write(&tx, pv_status[i], &drive_status_type, &s), 0);
            }
            assert_int_equal(plc_client_commit(&tx), PLC_OK);
        }
        cycle++;
        plc_class_begin(rt, 0, cycle, (int64_t)cycle * 400000);
        for (int s = 0; s < cfg.cls[0].nprograms; s++)
            plc_class_run_program(rt, 0, s);
        plc_class_end(rt, 0);
    }
}

static AxisState state_of(int i)
{
    AxisState s;
    assert_int_equal(plc_client_read(rt, pv_state[i], &axis_state_type, &s), 0);
    return s;
}

static void finish(void)
{
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

/* The interface Main1 reads: the configuration of every axis from the parameter set. */
static void test_axis_config_from_parameter_set(void **state)
{
    (void)state;
    start(table, 1, NULL);
    for (int i = 0; i < AXIS_COUNT; i++) {
        char name[PLC_PV_NAME_MAX];
        AxisConfigData c;
        name_of(name, sizeof name, "Axis_0%d.config", i);
        assert_int_equal(plc_client_read(rt, plc_client_find(rt, name), &axis_config_type, &c), 0);
        assert_true(c.bound);
        if (i < 3) {   /* MODEL.md: GearRatio 22, ThetaMin -0.70 rad, ThetaMax 1.60 rad */
            assert_true(c.gear_ratio == 22.0);
            assert_true(fabs(c.s_min - -0.70 * 22.0) < 1e-12 && fabs(c.s_max - 1.60 * 22.0) < 1e-12);
            assert_int_equal(c.brake_master, i == 0 ? -1 : 0);
        } else {       /* GearRatioAxis4 10, no arm limit, own brake */
            assert_true(c.gear_ratio == 10.0);
            assert_true(isinf(c.s_max));
            assert_int_equal(c.brake_master, -1);
        }
        assert_true(c.home_position == 0.0);                      /* home: theta = 0 */
        assert_true(fabs(c.jump_max - 628.0 * T) < 1e-12);        /* MotorSpeedMax x cycle */
    }
    run_cycles(2, 1);
    AxisState s = state_of(0);
    assert_int_equal(s.state, MC_STATE_DISABLED);
    assert_false(s.error);
    finish();
}

/* 8.3: axis 2 before axis 1 is refused with a message and its drive is never enabled;
 * after axis 1 (its brake opens all three) axis 2 starts. */
static void test_axis_1_first(void **state)
{
    (void)state;
    start(table, 1, NULL);
    want[1].power = 1;
    run_cycles(20, 1);
    AxisState s = state_of(1);
    assert_true(s.error);
    assert_int_equal(s.error_id, MC_ERR_START_ORDER);
    assert_string_equal(s.error_text, "start axis 1 first: its brake releases axes 1-3");
    assert_false(s.power_on);
    assert_false(max_enable_seen[1] & (DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE));
    assert_true(fabs(drv[1].pos - 0.002) == 0.0);    /* nothing moved */
    PlcFailure f[4];
    int n = plc_client_failures(rt, f, 4);
    assert_true(n >= 1);
    assert_int_equal(f[0].status, MC_ERR_START_ORDER);
    assert_non_null(strstr(f[0].msg, "axis 2 not started"));
    /* a reset clears the message, not the refusal: the drive stays off */
    want[1].reset = 1;
    run_cycles(3, 1);
    want[1].reset = 0;
    run_cycles(3, 1);
    assert_false(state_of(1).error);
    assert_false(state_of(1).power_on);
    assert_false(max_enable_seen[1] & DRIVE_CTRL_ENABLE);
    /* axis 1, then axis 2 again (a new request edge) */
    want[0].power = 1;
    run_cycles(5, 1);
    assert_true(state_of(0).power_on);
    want[1].power = 0;
    run_cycles(1, 1);
    assert_false(state_of(1).error);
    want[1].power = 1;
    want[2].power = 1;
    run_cycles(5, 1);
    assert_true(state_of(1).power_on);
    assert_true(state_of(2).power_on);
    assert_int_equal(state_of(1).state, MC_STATE_STANDSTILL);
    finish();
}

/* 8.3: motors start only in the home position; axis 1 needs all three arms there. */
static void test_start_only_in_home_position(void **state)
{
    (void)state;
    const double pos[AXIS_COUNT] = {0.0, 2.0 * HOME_TOL, 0.0, 0.0};
    start(table, 1, pos);
    want[0].power = 1;
    run_cycles(10, 1);
    AxisState s = state_of(0);
    assert_int_equal(s.error_id, MC_ERR_NOT_AT_HOME);
    assert_false(max_enable_seen[0] & DRIVE_CTRL_ENABLE);
    /* axis 4 has its own brake and is at home: it starts */
    want[3].power = 1;
    run_cycles(5, 1);
    assert_true(state_of(3).power_on);
    finish();
}

/* Axis 1 switched off while axes 2 and 3 are on: the shared brake closes on them, they go to
 * ErrorStop with the message and their drives are switched off. */
static void test_axis_1_off_closes_the_shared_brake(void **state)
{
    (void)state;
    start(table, 1, NULL);
    want[0].power = 1;
    run_cycles(5, 1);
    want[1].power = want[2].power = 1;
    run_cycles(5, 1);
    assert_true(state_of(2).power_on);
    want[0].power = 0;
    run_cycles(5, 1);
    for (int i = 1; i <= 2; i++) {
        AxisState s = state_of(i);
        assert_int_equal(s.state, MC_STATE_ERRORSTOP);
        assert_int_equal(s.error_id, MC_ERR_BRAKE);
        assert_string_equal(s.error_text, "brake closed: axis 1 switched off");
        assert_false(drv[i].out.status & DRIVE_ST_ENABLED);
    }
    finish();
}

/* Axis_00 powered (5 cycles), then a homing edge held 5 cycles and released. */
static void power_and_home_axis1(void)
{
    want[0].power = 1;
    run_cycles(5, 1);
    want[0].home = 1;
    run_cycles(5, 1);
    want[0].home = 0;
}

/* Power, home, a cyclic move; a lag fault; reset + power again: the set position starts
 * from the actual position, and the stale request still enabled does not move the axis. */
static void test_recovery_without_a_jump(void **state)
{
    (void)state;
    start(table, 1, NULL);
    power_and_home_axis1();
    AxisState s = state_of(0);
    assert_true(s.homed);
    assert_int_equal(s.state, MC_STATE_STANDSTILL);
    want[0].cyclic = 1;
    for (int k = 0; k < 100; k++) {   /* 40 ms at 50 rad/s motor side */
        want[0].s_set = 50.0 * T * k;
        want[0].torque_load = 0.5;
        run_cycles(1, 1);
    }
    s = state_of(0);
    assert_true(s.cyclic_active);
    assert_int_equal(s.state, MC_STATE_SYNCHRONIZED_MOTION);
    fake_drive_fault(&drv[0], DRIVE_ERR_LAG, 0);
    drv[0].pos -= 1.0;                 /* the arm sagged while the drive was off */
    run_cycles(5, 1);
    s = state_of(0);
    assert_int_equal(s.state, MC_STATE_ERRORSTOP);
    assert_int_equal(s.error_id, MC_ERR_DRIVE_FAULT);
    assert_int_equal(s.drive_error, DRIVE_ERR_LAG);
    assert_string_equal(s.error_text, "drive fault: lag error over its limit");
    double stale = want[0].s_set;
    want[0].reset = 1;
    run_cycles(10, 1);
    want[0].reset = 0;
    s = state_of(0);
    assert_int_equal(s.state, MC_STATE_DISABLED);   /* the drive is off: not Standstill */
    assert_false(drv[0].fault);
    /* MC_Power keeps its Error until its Enable falls: a restart is a new power edge */
    assert_int_equal(s.error_id, MC_ERR_DRIVE_FAULT);
    want[0].power = 0;
    run_cycles(1, 1);
    want[0].power = 1;     /* the stale cyclic request stays enabled throughout */
    run_cycles(10, 1);
    s = state_of(0);
    assert_true(s.power_on);
    assert_false(s.cyclic_active);   /* the move was aborted by the fault: it stays so */
    assert_true(fabs(s.s_set - s.s_act) < 1e-9);
    assert_true(fabs(s.s_set - stale) > 0.5);
    double held = drv[0].pos;
    run_cycles(20, 1);
    assert_true(fabs(drv[0].pos - held) < 1e-9);    /* nothing moves */
    /* enabled again with the stale set position: refused as a jump, nothing moves */
    want[0].cyclic = 0;
    run_cycles(1, 1);
    want[0].cyclic = 1;
    run_cycles(5, 1);
    s = state_of(0);
    assert_int_equal(s.error_id, MC_ERR_JUMP);
    assert_string_equal(s.error_text, "set position too far from actual: would jump");
    assert_false(s.cyclic_active);
    assert_true(fabs(drv[0].pos - held) < 1e-9);
    /* Main1 restarts its reference from the actual position: the move is taken */
    want[0].cyclic = 0;
    run_cycles(1, 1);
    want[0].cyclic = 1;
    want[0].s_set = state_of(0).s_act;
    run_cycles(2, 1);
    assert_true(state_of(0).cyclic_active);
    finish();
}

/* Axis_0i.state.stopping: high while a stop ramp runs, for the ramp's length. From 50 rad/s
 * motor at AXIS_STOP_DECEL_MOTOR (3141.6 rad/s^2) the set speed falls 1.2566 rad/s a cycle:
 * 50 / 1.2566 = 39.8, so 40 ramp steps (the cycle the ramp starts in takes the first); the
 * state published after steps 1..39 says stopping, after the 40th (speed 0) at rest; then low, Standstill (the cyclic move's end) or Stopping with MC_Stop Done
 * while stop stays high. */
static int ramp_cycles(void)
{
    int n = 0;
    for (int k = 0; k < 100; k++) {
        run_cycles(1, 1);
        n += state_of(0).stopping;
    }
    return n;
}

static void move_at_50(void)
{
    want[0].cyclic = 1;
    double s0 = state_of(0).s_act;
    for (int k = 0; k < 50; k++) {
        want[0].s_set = s0 + 50.0 * T * k;
        run_cycles(1, 1);
    }
    assert_true(state_of(0).cyclic_active);
    assert_false(state_of(0).stopping);
}

static void test_stopping_while_the_ramp_runs(void **state)
{
    (void)state;
    start(table, 1, NULL);
    power_and_home_axis1();
    move_at_50();
    want[0].cyclic = 0;   /* the cyclic move's end: its stop ramp */
    assert_int_equal(ramp_cycles(), 39);
    assert_int_equal(state_of(0).state, MC_STATE_STANDSTILL);
    move_at_50();
    want[0].stop = 1;     /* MC_Stop: Stopping, Done at rest, held while stop is high */
    assert_int_equal(ramp_cycles(), 39);
    AxisState a = state_of(0);
    assert_int_equal(a.state, MC_STATE_STOPPING);
    assert_true(a.done);
    finish();
}

/* No I/O driver declared the bus variables: the axes are unbound and say so. */
static void test_axis_without_a_drive(void **state)
{
    (void)state;
    start(table_no_bus, 0, NULL);
    want[0].power = 1;
    run_cycles(3, 0);
    AxisState s = state_of(0);
    assert_false(s.bound);
    assert_true(s.error);
    assert_int_equal(s.error_id, MC_ERR_AXIS_INVALID);
    assert_string_equal(s.error_text, "axis not bound to a drive");
    finish();
}

/* The descriptors of the bus frame and the axis interface are valid and cover their C
 * structs exactly (the twin's DriveCommand / DriveStatus must compare equal to these). */
static void test_interface_types(void **state)
{
    (void)state;
    const PlcType *types[] = {&drive_command_type, &drive_status_type, &axis_request_type,
                              &axis_state_type, &axis_config_type};
    const size_t sizes[] = {sizeof(DriveCommand), sizeof(DriveStatus), sizeof(AxisRequest),
                            sizeof(AxisState), sizeof(AxisConfigData)};
    char why[128];
    for (size_t i = 0; i < 5; i++) {
        if (plc_type_check(types[i], why, sizeof why) != 0)
            fail_msg("%s: %s", types[i]->name, why);
        assert_int_equal(plc_type_size(types[i]), sizes[i]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_interface_types),
        cmocka_unit_test(test_axis_config_from_parameter_set),
        cmocka_unit_test(test_axis_1_first),
        cmocka_unit_test(test_start_only_in_home_position),
        cmocka_unit_test(test_axis_1_off_closes_the_shared_brake),
        cmocka_unit_test(test_recovery_without_a_jump),
        cmocka_unit_test(test_stopping_while_the_ramp_runs),
        cmocka_unit_test(test_axis_without_a_drive),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
