/* test_main1_safestop.c -- the safe stop after a cycle-time violation, end to end on the
 * emulated X20CP1486 (plc_emulate_run, the real scheduler) with Main1, ErrorHandling and the
 * axis layer against the digital twin: during the 9.6 move at 100 m/s^2 a [fault] makes Main1
 * overrun by 900 us on one class-#1 cycle (reaction service). The classes stop, the bus runs
 * on, the bus master stops the axes on one common ramp (twin/sync_stop.h: every
 * axis down to 0 at the same instant max |v| / quickstop_decel), then the drives' quick-stop
 * end (DRIVE_CTRL_QUICKSTOP: hold, brake, off):
 * no torque over MotorTorqueMax, no fault, no end stop, brakes closed; clients still read; the
 * violation is counted; plc_client_service_reset restarts the classes, ErrorHandling lists the
 * safe stop, Main1's RESET re-powers the axes from where they stand and a new move reaches its
 * target. The client's part runs between bus cycles (plc_runtime_set_between): deterministic. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "drive/drive_frame_types.h"
#include "plc_runtime/plc_emulate.h"
#include "twin/twin.h"
#include "tests/main1/main1_harness.h"

#define TABLE_HEAD \
    "[system]\nreaction = service\ncost_model = fixed\ncost = 10 us\n" \
    "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n" \
    "programs = AxisConfig, Main1, Axis_00, Axis_01, Axis_02, Axis_03, ErrorHandling\n" \
    "[io]\ndriver = twin\ndrive_params = twin/acopos.params\n"
#define MOTOR_TORQUE_MAX 8.0  /* N m, MODEL.md MotorTorqueMax (= the drives' torque_max) */
static double QS_DECEL;        /* rad/s^2: acopos.params quickstop_decel (read in run) */

static const double TARGET[3] = {-0.1, -0.75, 0.3};  /* MODEL.md / thesis 9.6.1's target */

typedef enum Phase { P_MOTORS, P_FF, P_REST, P_MOVING, P_SERVICE, P_AFTER, P_RESET, P_MOVE2,
                     P_DONE } Phase;

typedef struct Script {
    Phase phase;
    int64_t t_phase;          /* ns: when the phase began */
    int pv_st[AXIS_COUNT];
    /* the calibration run: the class-#1 cycle of the move's peak speed */
    double peak_speed;        /* rad/s motor, any axis, while moving */
    uint64_t peak_cycle;
    /* the stop */
    int64_t t_service;        /* ns: service mode seen */
    double v0[3];             /* rad/s: |v_act| when it began */
    double v_prev[3];
    double v_max[3];          /* rad/s: the largest |v_act| in service mode */
    int n_service;            /* bus instants seen in service mode */
    double max_rise;          /* rad/s: the largest increase of |v_act| in one bus cycle */
    double peak_torque_stop;  /* N m over the stop */
    double peak_torque_move;  /* N m while moving */
    double t_still[AXIS_COUNT]; /* s after service mode: |v_act| first < 1 rad/s (the ramp's end) */
    double max_hold;          /* rad/s: |v_act| after that (holding; the other arms still brake) */
    double s_still[AXIS_COUNT]; /* rad: s_act then */
    double max_creep;         /* rad motor: |s_act - s_still| afterwards, to the end */
    int faults;               /* error_id != 0 seen */
    int all_off;              /* every axis disabled, brake closed, QUICKSTOP reported */
    int reads_ok;             /* clients read in service mode */
    int resets;
    uint64_t violations;
    /* after the reset */
    int safe_stop_listed;
    double final_error;       /* m */
    int reached;
} Script;

static Script S;

static DriveStatus drive_status(int i)
{
    DriveStatus st;
    memset(&st, 0, sizeof st);
    if (plc_client_read(H.rt, S.pv_st[i], &drive_status_type, &st) == PLC_OK)
        S.reads_ok++;
    return st;
}

static void next(Phase p, int64_t t)
{
    S.phase = p;
    S.t_phase = t;
}

/* The non-cyclic world at each bus instant (the HMI and the operator). */
static void between(PlcRuntime *rt, int64_t t, void *user)
{
    (void)user;
    if (t == 0)
        return; /* class #1 has not run yet */
    uint64_t cycle = (uint64_t)(t / 400000); /* class-#1 cycles run so far */
    MainStatus ms = h_status();
    switch (S.phase) {
    case P_MOTORS:
        if (!H.posted && !ms.motors_on && t == 400000)
            h_post((MainCommand){.code = CMD_MOTORS_ON});
        h_posted_acked();
        if (ms.motors_on) {
            h_post((MainCommand){.code = CMD_FF_SOURCE, .ff = MODEL_FF_EXACT, .switchspeed = 0.5});
            next(P_FF, t);
        }
        break;
    case P_FF:
        if (h_posted_acked())
            next(P_REST, t);
        break;
    case P_REST: /* 0.1 s at rest: the drives settle under gravity */
        if (t - S.t_phase >= 100000000) {
            h_post((MainCommand){.code = CMD_MOVE, .target = {TARGET[0], TARGET[1], TARGET[2]},
                               .acc = 100.0});
            next(P_MOVING, t);
        }
        break;
    case P_MOVING:
        h_posted_acked();
        for (int i = 0; i < 3; i++) {
            DriveStatus st = drive_status(i);
            if (fabs(st.v_act) > S.peak_speed) {
                S.peak_speed = fabs(st.v_act);
                S.peak_cycle = cycle;
            }
            S.peak_torque_move = fmax(S.peak_torque_move, fabs(st.torque_act));
        }
        if (plc_client_service_mode(rt)) {
            S.t_service = t;
            for (int i = 0; i < 3; i++)
                S.v0[i] = S.v_prev[i] = fabs(drive_status(i).v_act);
            next(P_SERVICE, t);
        } else if (H.posted == 0 && t - S.t_phase > 4000000 && ms.state == STATE_WAIT) {
            next(P_DONE, t); /* the calibration run: the move ended */
        }
        break;
    case P_SERVICE: {
        int off = 1;
        for (int i = 0; i < 3; i++) {
            DriveStatus st = drive_status(i);
            double v = fabs(st.v_act);
            S.v_max[i] = fmax(S.v_max[i], v);
            if (S.t_still[i] < 0 && v < 1.0) {
                S.t_still[i] = (double)(t - S.t_service) * 1e-9;
                S.s_still[i] = st.s_act;
            }
            if (S.t_still[i] >= 0)
                S.max_creep = fmax(S.max_creep, fabs(st.s_act - S.s_still[i]));
            if (S.t_still[i] < 0 && S.n_service >= 4) /* from the instants the drives had the bit */
                S.max_rise = fmax(S.max_rise, v - S.v_prev[i]);
            if (S.t_still[i] >= 0)
                S.max_hold = fmax(S.max_hold, v);
            S.v_prev[i] = v;
            S.peak_torque_stop = fmax(S.peak_torque_stop, fabs(st.torque_act));
            S.faults |= st.error_id != 0;
            off &= !(st.status & DRIVE_ST_ENABLED) && !(st.status & DRIVE_ST_BRAKE_OPEN) &&
                   (st.status & DRIVE_ST_QUICKSTOP);
        }
        S.n_service++;
        if (off && !S.all_off) {
            S.all_off = 1;
            next(P_SERVICE, t);
        }
        /* 50 ms after the last brake closed, the operator resets the runtime */
        if (S.all_off && t - S.t_phase >= 50000000) {
            S.violations = plc_client_violations(rt);
            assert_int_equal(plc_client_service_reset(rt), PLC_OK);
            assert_int_equal(plc_client_service_reset(rt), PLC_ERR_STATE); /* once only */
            S.resets++;
            next(P_AFTER, t);
        }
        break;
    }
    case P_AFTER: /* class #1 runs again: ErrorHandling lists the safe stop, Main1 in ERROR */
        if (t - S.t_phase >= 20000000) {
            ErrorList l = h_errors();
            for (uint32_t k = 0; k < l.count && k < ERROR_LIST_MAX; k++)
                S.safe_stop_listed |= l.entry[k].code == ERR_CODE_SAFE_STOP;
            h_post((MainCommand){.code = CMD_RESET});
            next(P_RESET, t);
        }
        break;
    case P_RESET:
        h_posted_acked();
        if (!H.posted && ms.motors_on && !ms.error) {
            h_post((MainCommand){.code = CMD_MOVE, .target = {0.0, -0.8, 0.0}, .acc = 50.0});
            next(P_MOVE2, t);
        } else if (!H.posted && !ms.motors_on && t - S.t_phase == 40000000) {
            h_post((MainCommand){.code = CMD_MOTORS_ON}); /* the axes were switched off */
        }
        break;
    case P_MOVE2:
        h_posted_acked();
        if (!H.posted && t - S.t_phase > 4000000 && ms.state == STATE_WAIT &&
            t - S.t_phase > 400000000) {
            S.final_error = sqrt(ms.p_act[0] * ms.p_act[0] + (ms.p_act[1] + 0.8) * (ms.p_act[1] + 0.8) +
                                 ms.p_act[2] * ms.p_act[2]);
            S.reached = ms.state == STATE_WAIT && !ms.error;
            next(P_DONE, t);
        }
        break;
    case P_DONE:
        break;
    }
}

/* One emulated run of `seconds`, with Main1's 900 us overrun on class-#1 cycle fault_cycle
 * (0: none). */
static void run(uint64_t fault_cycle, double seconds)
{
    char table[1024];
    h_table_with_overrun(table, sizeof table, TABLE_HEAD, fault_cycle);
    memset(&S, 0, sizeof S);
    DriveParamSet dp;
    assert_int_equal(drive_params_load("twin/acopos.params", &dp, NULL), 0);
    QS_DECEL = dp.axis[0].quickstop_decel;
    h_register_io = twin_register;
    h_start(table);
    for (int i = 0; i < AXIS_COUNT; i++) {
        S.pv_st[i] = plc_client_find(H.rt, drive_status_pv[i]);
        assert_true(S.pv_st[i] >= 0);
        S.t_still[i] = -1;
    }
    h_emulate(between, seconds);
}

static void test_safe_stop_during_move(void **state)
{
    (void)state;
    /* calibration: the same run without the fault, for the cycle of the peak speed */
    run(0, 1.5);
    assert_int_equal(S.phase, P_DONE);
    uint64_t k = S.peak_cycle;
    double v_peak = S.peak_speed;
    h_finish();
    assert_true(k > 0 && v_peak > 100.0);

    run(k, 3.0);
    printf("safe stop: Main1 overruns on class-#1 cycle %llu at %.0f rad/s motor (peak torque "
           "while moving %.2f N m); quick stop: |v| from %.1f %.1f %.1f rad/s, still after "
           "%.1f %.1f %.1f ms (common ramp max v0/%g: %.1f ms), peak torque %.2f N m, max rise "
           "%.2f rad/s, hold %.2f rad/s creep %.4f rad, faults %d, all off %d; violations %llu; safe stop listed %d; new move "
           "reached %d, final error %.2e m\n",
           (unsigned long long)k, v_peak, S.peak_torque_move, S.v0[0], S.v0[1], S.v0[2],
           S.t_still[0] * 1e3, S.t_still[1] * 1e3, S.t_still[2] * 1e3, QS_DECEL,
           fmax(S.v0[0], fmax(S.v0[1], S.v0[2])) / QS_DECEL * 1e3,
           S.peak_torque_stop, S.max_rise, S.max_hold, S.max_creep, S.faults, S.all_off, (unsigned long long)S.violations,
           S.safe_stop_listed, S.reached, S.final_error);
    assert_true(S.t_service > 0);            /* service mode came */
    assert_int_equal(S.violations, 1);       /* the one injected, counted */
    assert_true(S.reads_ok > 0);             /* clients read while in service mode */
    assert_int_equal(S.faults, 0);           /* no lag error, no end stop, no plant failure */
    assert_true(S.all_off);                  /* held, brakes closed, drives off, QUICKSTOP */
    assert_true(S.peak_torque_stop <= MOTOR_TORQUE_MAX + 1e-9);
    /* one common ramp: T_s = max v0 / quickstop_decel for every axis (sync_stop.h); an axis is
     * below 1 rad/s from T_s (1 - 1 / v0_i) on (its speed falls linearly to 0 at T_s), give or
     * take the bus (2 cycles), the frozen frames (2 cycles) and the loops' lag (1/pos_kv = 14 ms) */
    double t_s = fmax(S.v0[0], fmax(S.v0[1], S.v0[2])) / QS_DECEL;
    for (int i = 0; i < 3; i++) {
        assert_true(S.t_still[i] >= 0);
        assert_true(S.t_still[i] <= t_s + 4 * 0.4e-3 + 0.014 + 1e-9);
        if (S.v0[i] > 10.0)
            assert_true(S.t_still[i] >= t_s * (1.0 - 1.0 / S.v0[i]) - 4 * 0.4e-3);
    }
    /* monotonic but for the frozen frames: the drives held the last set position for two bus
     * cycles (one stale frame, one in flight) and braked at up to torque_max / J = 15,000 rad/s^2,
     * then the ramp, which continues from the last fresh frame, asks for the lost speed back:
     * at most 15,000 x 0.8 ms = 12 rad/s (the old per-axis stop started from the measured speed
     * and stayed within 2 rad/s; the common ramp trades that for the path) */
    assert_true(S.max_rise < 8.0 / 5.21e-4 * 0.8e-3);
    /* then it holds: the position loop rings out the ramp's end (its lag, ~5e-3 rad at
     * 4000 rad/s^2 in test_acopos_quickstop) against the coupling of the arms still braking,
     * and the brake takes over: the axis moves on by at most 0.05 rad motor (2e-3 rad, 0.1 deg
     * at the arm, r = 22), whatever its speed ripple (reported) */
    assert_true(S.max_creep < 0.05);
    assert_true(S.resets == 1);
    assert_true(S.safe_stop_listed);         /* reported to the application */
    assert_int_equal(S.phase, P_DONE);
    assert_true(S.reached);                  /* the robot moves again ... */
    assert_true(S.final_error < 1e-4);       /* ... to its target (as test_main1_twin: 1e-4 m) */
    h_finish();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_safe_stop_during_move),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
