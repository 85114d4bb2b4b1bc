/* test_main1_syncstop.c -- the path-keeping safe stop on the emulated X20CP1486 (plc_emulate_run)
 * with Main1, ErrorHandling and the axis layer against the digital twin: a fast straight move
 * (the thesis' 9.6.1 target at 160 m/s^2), a 900 us overrun of Main1 at the move's peak speed
 * (class #1, reaction service). The bus master's common ramp (twin/sync_stop.h) keeps
 * the TCP within the derived bound of the straight path and inside the workspace; the drives'
 * own per-axis quick stop ([io] safe_stop = drive, the old behaviour) leaves the path by more
 * than that bound, so the test tells the two apart. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "plc_runtime/plc_emulate.h"
#include "twin/twin.h"
#include "robot/kinematics.h"
#include "tests/main1/main1_harness.h"
#include "tests/support/fk_bound.h"

#define TABLE_HEAD \
    "[system]\nreaction = service\ncost_model = fixed\ncost = 10 us\n" \
    "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n" \
    "programs = AxisConfig, Main1, Axis_00, Axis_01, Axis_02, Axis_03, ErrorHandling\n" \
    "[io]\ndriver = twin\ndrive_params = twin/acopos.params\n"
/* m: the TCP's tracking error allowed on top of the ramp's geometry: the soak's (SOAK_WS_TOL_M,
 * 7 x the reference moves' largest TCP error 1.4e-4 m at 160 m/s^2) */
#define TRACKING_M 1e-3
#define ACC 160.0 /* m/s^2: the operator's fastest moves (tests/soak/README.md) */

static const double TARGET[3] = {-0.1, -0.75, 0.3}; /* MODEL.md / thesis 9.6.1's target */

typedef struct Run {
    int phase;                /* 0 motors, 1 ff, 2 rest, 3 moving, 4 service, 5 done */
    int64_t t_phase;
    RobotParameter P;
    double p_start[3];        /* m: the TCP at rest before the move (the line's start) */
    double peak_speed;        /* rad/s motor, calibration */
    uint64_t peak_cycle;
    int service_seen, planned;
    double bound_m;           /* m: the derived bound of the stop, from the plan */
    double dtheta_stop;       /* rad: |delta theta| of the ramp (arm side) */
    double max_off_line;      /* m: the TCP's largest distance from the straight path */
    double max_ws_excess;     /* m: the largest excess over the workspace cylinder */
    int64_t t_service;
} Run;

static Run R;

static void tcp(double p[3])
{
    double th[4], dth[4];
    plant_arm_state(twin_driver_instance()->plant, th, dth);
    assert_int_equal(kin_forward(&R.P, th, p, NULL), KIN_OK);
}

/* Distance of p from the straight line through p_start and TARGET. */
static double off_line(const double p[3])
{
    double d[3], q[3], dd = 0, qd = 0, qq = 0;
    for (int i = 0; i < 3; i++) {
        d[i] = TARGET[i] - R.p_start[i];
        q[i] = p[i] - R.p_start[i];
        dd += d[i] * d[i];
        qd += q[i] * d[i];
    }
    for (int i = 0; i < 3; i++) {
        double r = q[i] - qd / dd * d[i];
        qq += r * r;
    }
    return sqrt(qq);
}

/* The bound of the TCP's distance from the path while the ramp runs (tests/soak/README.md,
 * finding 8): the arm angles move on the straight joint segment theta0 + u dtheta (u in [0, 1],
 * dtheta = v_arm T_s / 2, theta0 where the plan took over) whose start tangent J v is the
 * path's, so the TCP leaves the path's line by at most max |P D^2 FK[dtheta, dtheta]| / 2 on
 * that segment (fk_segment_bow; x 1.2 for the Hessian between its 41 points and the axes' lag
 * off theta0); the speed is the chord of the last two frames, a tangent half a sample old,
 * which tilts the start by T / T_s of the stop, adding that fraction of the bow twice
 * (the tangent's error, |dtheta| (T / T_s) of arm angle, through the same second derivative);
 * plus the tracking error. */
static double stop_bound(const Twin *tw)
{
    double th[4], dth[4], d[3], dd = 0.0, seg[3];
    plant_arm_state(tw->plant, th, dth);
    for (int i = 0; i < 3; i++) {
        d[i] = TARGET[i] - R.p_start[i];
        dd += d[i] * d[i];
        seg[i] = tw->sync.v0[i] / R.P.GearRatio * tw->sync.t_s / 2;
    }
    for (int i = 0; i < 3; i++)
        d[i] /= sqrt(dd);
    R.dtheta_stop = sqrt(seg[0] * seg[0] + seg[1] * seg[1] + seg[2] * seg[2]);
    double bow = fk_segment_bow(&R.P, th, seg, d, 40);
    assert_true(bow >= 0.0);
    return 1.2 * bow * (1.0 + 2.0 * tw->sync.bus_s / tw->sync.t_s) + TRACKING_M;
}

static void between(PlcRuntime *rt, int64_t t, void *user)
{
    (void)user;
    if (t == 0)
        return;
    MainStatus ms = h_status();
    double p[3];
    switch (R.phase) {
    case 0:
        if (!H.posted && !ms.motors_on && t == 400000)
            h_post((MainCommand){.code = CMD_MOTORS_ON});
        h_posted_acked();
        if (ms.motors_on) {
            h_post((MainCommand){.code = CMD_FF_SOURCE, .ff = MODEL_FF_EXACT, .switchspeed = 0.5});
            R.phase = 1;
        }
        break;
    case 1:
        if (h_posted_acked()) {
            R.phase = 2;
            R.t_phase = t;
        }
        break;
    case 2:
        if (t - R.t_phase >= 100000000) {
            R.P = twin_driver_instance()->pp.robot; /* the true robot (MODEL.md's) */
            tcp(R.p_start);
            h_post((MainCommand){.code = CMD_MOVE, .target = {TARGET[0], TARGET[1], TARGET[2]},
                               .acc = ACC});
            R.phase = 3;
            R.t_phase = t;
        }
        break;
    case 3: {
        h_posted_acked();
        const Twin *tw = twin_driver_instance();
        for (int i = 0; i < 3; i++)
            if (fabs(tw->st_seen[i].v_act) > R.peak_speed) {
                R.peak_speed = fabs(tw->st_seen[i].v_act);
                R.peak_cycle = (uint64_t)(t / 400000);
            }
        if (plc_client_service_mode(rt)) {
            R.phase = 4;
            R.t_service = t;
        } else if (!H.posted && t - R.t_phase > 4000000 && ms.state == STATE_WAIT) {
            R.phase = 5; /* the calibration run: the move ended */
        }
        break;
    }
    case 4: {
        const Twin *tw = twin_driver_instance();
        if (!R.planned && tw->stop_phase == 1) {
            R.planned = 1;
            R.bound_m = stop_bound(tw);
        }
        tcp(p);
        R.max_off_line = fmax(R.max_off_line, off_line(p));
        double r = hypot(p[0], p[2]) - R.P.WorkspaceRadius;
        double e = fmax(r, fmax(R.P.WorkspaceYMin - p[1], p[1] - R.P.WorkspaceYMax));
        R.max_ws_excess = fmax(R.max_ws_excess, e);
        if (t - R.t_service > 400000000)
            R.phase = 5; /* 0.4 s: stopped, braked and off */
        break;
    }
    default:
        break;
    }
}

static void run(const char *safe_stop, uint64_t fault_cycle, double seconds)
{
    char head[1024], table[1024];
    snprintf(head, sizeof head, "%ssafe_stop = %s\n", TABLE_HEAD, safe_stop);
    h_table_with_overrun(table, sizeof table, head, fault_cycle);
    memset(&R, 0, sizeof R);
    h_register_io = twin_register;
    h_start(table);
    h_emulate(between, seconds);
}

static void test_stop_keeps_the_path(void **state)
{
    (void)state;
    run("path", 0, 1.5); /* calibration: the cycle of the peak speed */
    assert_int_equal(R.phase, 5);
    uint64_t k = R.peak_cycle;
    double v_peak = R.peak_speed;
    h_finish();
    assert_true(k > 0 && v_peak > 100.0);

    run("path", k, 1.0);
    Run path = R;
    uint64_t syncstops = twin_driver_instance()->stats.syncstop_stops;
    h_finish();
    run("drive", k, 1.0);
    Run drive = R;
    h_finish();
    printf("sync stop: overrun at class-#1 cycle %llu (%.0f rad/s motor, %g m/s^2 move); "
           "ramp |dtheta| %.3f rad arm, derived bound %.2f mm; off the path: common ramp %.3f mm, "
           "per-axis quick stop %.3f mm; outside the workspace by %.3f / %.3f mm\n",
           (unsigned long long)k, v_peak, ACC, path.dtheta_stop, path.bound_m * 1e3,
           path.max_off_line * 1e3, drive.max_off_line * 1e3, path.max_ws_excess * 1e3,
           drive.max_ws_excess * 1e3);
    assert_int_equal(path.phase, 5);
    assert_true(path.planned && syncstops == 1);    /* the master's ramp ran, no fallback */
    assert_true(path.max_off_line <= path.bound_m); /* within the derived bound of the path */
    assert_true(path.max_ws_excess <= 0.0);         /* inside the workspace cylinder */
    /* the old per-axis stop leaves the path by more than that bound */
    assert_int_equal(drive.phase, 5);
    assert_false(drive.planned);
    assert_true(drive.max_off_line > path.bound_m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stop_keeps_the_path),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
