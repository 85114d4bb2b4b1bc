/* test_main1_stopmargin.c -- a motion is accepted only if the safe stop from every point of it
 * ends inside the workspace (tasks/README.md, STATE_CHECK_WORKSPACE; tests/soak/README.md,
 * finding 8): a fast move to a target near the wall is refused with the reason and nothing
 * moves, the same move at a lower acceleration is accepted, a fast line jog is border-stopped
 * earlier, a circle near the wall is refused at its speed and accepted slower, and on the twin
 * a class-#1 overrun late in the fastest accepted move near the wall
 * (the bus master's common ramp, twin/sync_stop.h) keeps the TCP inside. The
 * expectations come from this file's own computation of the ramp (the quintic of 5.1 sampled
 * at the cycle, kin_inverse / kin_joint_velocity, kin_forward at the ramp's end). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "plc_runtime/plc_emulate.h"
#include "twin/drive_params.h"
#include "twin/twin.h"
#include "robot/kinematics.h"
#include "tasks/main/state_machine.h"
#include "tests/main1/main1_harness.h"
#include "tests/support/fk_bound.h"

#define T_S 0.4e-3 /* s: class #1 = the bus cycle */
#define A_Q 4000.0 /* rad/s^2 motor: acopos.params quickstop_decel (test_the_rule_takes_the_drives) */
/* m: the TCP's tracking error on top of the ramp's geometry: the soak's (7 x the reference
 * moves' largest TCP error 1.4e-4 m at 160 m/s^2) */
#define TRACKING_M 1e-3

/* m: at rest the ramp's end is FK(IK(p)) of a set pose the border rule put at the wall (to
 * 1e-12 m, test_main1_border): the round trip reproduces it to far better than this */
#define ROUND_M 1e-9

static const double START[3] = {-0.3, -0.75, 0.0};  /* m: the move's start, at rest */
static const double TARGET[3] = {0.43, -0.75, 0.0}; /* m: 20 mm inside the wall (R 0.45) */

static RobotParameter P;
static MainCore C;
static double a_q_rule = A_Q; /* rad/s^2 motor: the deceleration this file's computation takes */

static double excess(const double p[3])   /* m outside the cylinder, < 0 inside */
{
    double r = hypot(p[0], p[2]) - P.WorkspaceRadius;
    return fmax(r, fmax(P.WorkspaceYMin - p[1], p[1] - P.WorkspaceYMax));
}

/* Where the common ramp from arm angles th at arm rates w ends (sync_stop_plan: T_s = max |w|
 * GearRatio / a_q in whole bus cycles, rounded up; theta + w T_s / 2). */
static void ramp_end(const double th[3], const double w[3], double pe[3])
{
    double wm = fmax(fabs(w[0]), fmax(fabs(w[1]), fabs(w[2])));
    double n = ceil(wm * P.GearRatio / a_q_rule / T_S - 1e-9), ts[3];
    for (int i = 0; i < 3; i++)
        ts[i] = th[i] + w[i] * n * T_S / 2.0;
    assert_int_equal(kin_forward(&P, ts, pe, NULL), KIN_OK);
}

/* The largest excess of the ramp's end over the move START -> TARGET at acc, sampled as Main1
 * sends it (t = k T, the last at tf), the speed the difference of two samples over T (what the
 * bus master measures); *k_worst: the sample index of it. */
static double move_stop_excess(double acc, int *k_worst)
{
    double d = 0.0, prev[3], worst = -INFINITY, t = 0.0;
    for (int i = 0; i < 3; i++)
        d += (TARGET[i] - START[i]) * (TARGET[i] - START[i]);
    double tf = sqrt(10.0 * sqrt(d) * sqrt(3.0) / (3.0 * acc));   /* 5.1's quintic */
    assert_int_equal(kin_inverse(&P, START, prev, NULL), KIN_OK);
    for (int k = 1; t < tf; k++) {
        t = k * T_S > tf - 1e-9 * T_S ? tf : k * T_S;
        double u = t / tf, s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u), p[3], th[3], w[3], pe[3];
        for (int i = 0; i < 3; i++)
            p[i] = START[i] + s * (TARGET[i] - START[i]);
        assert_int_equal(kin_inverse(&P, p, th, NULL), KIN_OK);
        for (int i = 0; i < 3; i++) {
            w[i] = (th[i] - prev[i]) / T_S;
            prev[i] = th[i];
        }
        ramp_end(th, w, pe);
        if (excess(pe) > worst) {
            worst = excess(pe);
            *k_worst = k;
        }
    }
    return worst;
}

static void cycle_until(MainState s, int max)
{
    for (int k = 0; k < max && C.state != s; k++)
        main_core_step(&C);
    assert_int_equal(C.state, s);
}

/* Main1's state machine at rest at START. */
static void core_at_start(void)
{
    robot_param_default(&P);
    assert_int_equal(main_core_init(&C, &P, T_S), 0);
    C.stop_decel = A_Q;   /* what Main1 reads from the drives (test_the_rule_takes_the_drives) */
    MainCommand m = {.code = CMD_MOVE, .target = {START[0], START[1], START[2]}, .acc = 20.0};
    assert_null(main_core_command(&C, &m));
    main_core_step(&C);
    cycle_until(STATE_WAIT, 20000);
    assert_false(C.refused);
}

/* Main1's verdict on the move START -> TARGET at acc: 1 accepted (MOVING), 0 refused. */
static int core_accepts(double acc)
{
    core_at_start();
    MainCommand m = {.code = CMD_MOVE, .target = {TARGET[0], TARGET[1], TARGET[2]}, .acc = acc};
    assert_null(main_core_command(&C, &m));
    for (int k = 0; k < 20000 && C.state == STATE_CHECK_WORKSPACE; k++)
        main_core_step(&C);
    return C.state == STATE_MOVING;
}

/* Main1 on drives whose quick-stop deceleration is a_q (the harness' fake drives, read over
 * the parameter channel): the move START -> TARGET at acc, 1 when it runs, 0 when its check
 * refuses it; *why the refusal (a command's or the check's). */
static int main1_runs_move(double a_q, double a_q_axis2, double acc, char *why, size_t n)
{
    h_start(h_table);
    for (int i = 0; i < AXIS_COUNT; i++)
        H.drv[i].par[DRIVE_PAR_QUICKSTOP_DECEL] = i == 1 ? a_q_axis2 : a_q;
    h_motors_on(MODEL_FF_EXACT);
    MainReply r = h_move(START[0], START[1], START[2], 20.0);
    int runs = 0;
    if (r.accepted) {
        assert_true(h_until_state(STATE_WAIT, 20000));
        r = h_move(TARGET[0], TARGET[1], TARGET[2], acc);
    }
    if (r.accepted) {
        for (int k = 0; k < 20000 && h_status().state == STATE_CHECK_WORKSPACE; k++)
            h_cycle();
        runs = h_status().state == STATE_MOVING;
        snprintf(why, n, "%s", h_status().message);
    } else {
        snprintf(why, n, "%s", r.reason);
    }
    h_finish();
    return runs;
}

/* The safe stop's deceleration is the drives': the shipped drive table's is A_Q (and the fake
 * drives'); with drives that stop at half of it, a move this file's computation accepts at A_Q
 * but not at A_Q / 2 is refused by Main1 too, and drives that disagree start no motion. */
static void test_the_rule_takes_the_drives(void **state)
{
    (void)state;
    DriveParamSet set;
    ParseError e;
    char why[MAIN1_TEXT_MAX];
    int k;
    assert_int_equal(drive_params_load("twin/acopos.params", &set, &e), 0);
    for (int i = 0; i < 3; i++)
        assert_true(set.axis[i].quickstop_decel == A_Q);
    assert_true(FAKE_DRIVE_QUICKSTOP_DECEL == A_Q);
    const double acc = 60.0;
    robot_param_default(&P);
    assert_true(move_stop_excess(acc, &k) < 0.0);   /* inside at A_Q ... */
    a_q_rule = A_Q / 2.0;
    double ex = move_stop_excess(acc, &k);
    a_q_rule = A_Q;
    assert_true(ex > 0.0);                          /* ... outside at A_Q / 2 */
    assert_true(main1_runs_move(A_Q, A_Q, acc, why, sizeof why));
    assert_false(main1_runs_move(A_Q / 2.0, A_Q / 2.0, acc, why, sizeof why));
    printf("drives at %.0f rad/s^2: %s\n", A_Q / 2.0, why);
    assert_true(strncmp(why, "safe stop from (", 16) == 0);
    assert_false(main1_runs_move(A_Q, 3000.0, 20.0, why, sizeof why));
    printf("axis 2 at 3000 rad/s^2: %s\n", why);
    assert_non_null(strstr(why, "decelerations differ"));
}

/* 160 m/s^2 towards a target 20 mm inside the wall: the ramp from late samples runs past it
 * and out (this file's computation says so); refused with the reason, needing a reset, and the
 * set values never left START. */
static void test_fast_move_to_the_wall_refused(void **state)
{
    (void)state;
    int k;
    robot_param_default(&P);
    double ex = move_stop_excess(160.0, &k);
    assert_true(ex > 0.0);
    assert_false(core_accepts(160.0));
    assert_int_equal(C.state, STATE_WAIT);
    assert_true(C.refused);
    printf("refused: %s (largest excess of a ramp's end %.2f mm at sample %d)\n", C.message,
           ex * 1e3, k);
    assert_true(strncmp(C.message, "safe stop from (", 16) == 0);
    assert_non_null(strstr(C.message, "mm outside: reset"));
    for (int i = 0; i < 3; i++) {   /* nothing moved: the set pose is START, at rest */
        assert_true(C.smp.p[i] == START[i]);
        assert_true(C.js.dtheta[i] == 0.0);
    }
    MainCommand again = {.code = CMD_MOVE, .target = {0.0, -0.75, 0.0}, .acc = 20.0};
    assert_string_equal(main_core_command(&C, &again),
                        "the last path left the workspace: reset first");
}

/* The same move at 60 m/s^2: every ramp's end inside (this file's computation), accepted, at
 * the target; and Main1's verdict switches where this file's does (to 0.5 m/s^2). */
static void test_lower_acc_accepted(void **state)
{
    (void)state;
    int k;
    robot_param_default(&P);
    assert_true(move_stop_excess(60.0, &k) < 0.0);
    assert_true(core_accepts(60.0));
    cycle_until(STATE_WAIT, 20000);
    for (int i = 0; i < 3; i++)
        assert_true(fabs(C.smp.p[i] - TARGET[i]) < 1e-9);
    double lo = 60.0, hi = 160.0;   /* this file's limit: the largest acc with every end inside */
    while (hi - lo > 0.5) {
        double mid = 0.5 * (lo + hi);
        robot_param_default(&P);
        *(move_stop_excess(mid, &k) <= 0.0 ? &lo : &hi) = mid;
    }
    printf("the fastest move accepted to (%.2f, %.2f, %.2f): %.1f .. %.1f m/s^2\n", TARGET[0],
           TARGET[1], TARGET[2], lo, hi);
    assert_true(core_accepts(lo));
    assert_false(core_accepts(hi));
}

/* The largest excess of the ramp's end from the line jog's samples (the speed through the
 * inverse Jacobian) up to rest; *r_rest: the radius where it came to rest. */
static double jog_run(double decel, double v, double acc, int profile, double *r_rest)
{
    core_at_start();
    C.stop_decel = decel;
    MainCommand j = {.code = CMD_JOG_LINE, .dir = {1.0, 0.0, 0.0}, .speed = v, .acc = acc,
                     .profile = profile};
    assert_null(main_core_command(&C, &j));
    double worst = -INFINITY;
    for (int k = 0; k < 20000 && (k == 0 || C.state != STATE_WAIT); k++) {
        main_core_step(&C);
        assert_int_not_equal(C.state, STATE_ERROR);
        double th[3], w[3], pe[3];
        assert_int_equal(kin_joint_velocity(&P, C.smp.p, C.smp.v, th, w, NULL), KIN_OK);
        ramp_end(th, w, pe);
        worst = fmax(worst, excess(pe));
    }
    assert_int_equal(C.state, STATE_WAIT);
    assert_string_equal(C.message, "jog stopped at the workspace border");
    *r_rest = hypot(C.smp.p[0], C.smp.p[2]);
    return worst;
}

/* A line jog at 2 m/s, ramp 200 m/s^2, towards the wall: its own stop needs 15 mm, the ramp
 * from 2 m/s more (about v T_s / 2 with T_s = 2 m/s / 0.35 m lever x 22 / 4000 = 31 ms: 31 mm),
 * so the border stop begins earlier than the jog's own stop alone would (decel 0: the old
 * rule), and no ramp's end from any sample of it, its stop ramp included, leaves the cylinder
 * (state_machine.c ramp_safe_stops_inside); the same for both profiles and softer jogs. */
static void test_line_jog_stops_earlier(void **state)
{
    (void)state;
    double r_new, r_old;
    double ex_new = jog_run(A_Q, 2.0, 200.0, 0, &r_new);
    double ex_old = jog_run(0.0, 2.0, 200.0, 0, &r_old);
    printf("line jog 2 m/s, 200 m/s^2: rest at r = %.4f m (own stop only: %.4f m); the ramp's "
           "end: %.2f mm out at most (own stop only: %.2f mm)\n", r_new, r_old, ex_new * 1e3,
           ex_old * 1e3);
    assert_true(ex_old > 0.0);               /* the old rule let the ramp out */
    assert_true(r_new < r_old - 0.005);      /* stopped earlier: by more than 5 mm */
    assert_true(ex_new <= ROUND_M);
    /* Near the end of the jog's own ramp (at the border) the ramp of the bus master lasts at
     * least one cycle: half a cycle's travel at a crawl. With the cubic's v = 3 v0 u^2 / T_r^2
     * (u = time to the end, T_r = 1.5 v0 / a) the end passes the rest point by at most
     * max_u (v dt / 2 - v0 u^3 / T_r^2) = v0 dt^3 / (2 T_r^2) = a^2 dt^3 / (4.5 v0) (0.07 um at
     * 0.5 m/s, 50 m/s^2); the quintic's v ~ u^3 gives less. */
    const double v[] = {0.5, 1.0, 2.0}, acc[] = {5.0, 50.0, 200.0};
    for (int prof = 0; prof <= 1; prof++)
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++) {
                double ex = jog_run(A_Q, v[i], acc[k], prof, &r_new);
                double crawl = acc[k] * acc[k] * T_S * T_S * T_S / (4.5 * v[i]);
                if (ex > crawl + ROUND_M)
                    fail_msg("jog %g m/s %g m/s^2 profile %d: a ramp's end %.3e m out", v[i],
                             acc[k], prof, ex);
            }
}

/* The largest excess of the ramp's end from the circle about (0, y, 0) of radius r at w
 * (Main1's 360 points, the speed w r along the tangent through the inverse Jacobian). */
static double circle_stop_excess(double y, double r, double w)
{
    double worst = -INFINITY;
    for (int k = 0; k < 360; k++) {
        double phi = MAIN_TWO_PI * k / MAIN_CIRCLE_POINTS, th[3], dth[3], pe[3];
        double p[3] = {r * sin(phi), y, r * cos(phi)}, v[3] = {w * r * cos(phi), 0.0, -w * r * sin(phi)};
        assert_int_equal(kin_joint_velocity(&P, p, v, th, dth, NULL), KIN_OK);
        ramp_end(th, dth, pe);
        worst = fmax(worst, excess(pe));
    }
    return worst;
}

static const char *circle_at(double y, double r, double w)
{
    robot_param_default(&P);
    assert_int_equal(main_core_init(&C, &P, T_S), 0);
    C.stop_decel = A_Q;
    MainCommand m = {.code = CMD_MOVE, .target = {0.0, y, r}, .acc = 20.0};
    assert_null(main_core_command(&C, &m));
    main_core_step(&C);
    cycle_until(STATE_WAIT, 20000);
    MainCommand j = {.code = CMD_JOG_CIRCLE, .centre = {0.0, 0.0, 0.0}, .speed = w, .acc = 400.0};
    assert_null(main_core_command(&C, &j));
    for (int k = 0; k < 2000 && C.state == STATE_CHECK_WORKSPACE; k++)
        main_core_step(&C);
    return C.state == STATE_REF_CHANGE ? NULL : C.message;
}

/* A circle 20 mm inside the wall at 14 rad/s (6.0 m/s): the tangent's ramp leaves the cylinder
 * (this file's computation), refused with the reason; at 8 rad/s every end inside, accepted,
 * and a JOG_SPEED above the checked speed refused, one below it taken. */
static void test_circle_near_the_wall(void **state)
{
    (void)state;
    robot_param_default(&P);
    assert_true(circle_stop_excess(-0.75, 0.43, 14.0) > 0.0);
    const char *why = circle_at(-0.75, 0.43, 14.0);
    assert_non_null(why);
    assert_true(C.refused);
    assert_true(strncmp(why, "safe stop from (", 16) == 0);
    robot_param_default(&P);
    assert_true(circle_stop_excess(-0.75, 0.43, 8.0) < 0.0);
    assert_null(circle_at(-0.75, 0.43, 8.0));
    main_core_step(&C);
    cycle_until(STATE_JOGGING, 10);
    MainCommand fast = {.code = CMD_JOG_SPEED, .speed = 10.0, .acc = 400.0};
    assert_string_equal(main_core_command(&C, &fast),
                        "jog speed: faster than the circle's checked safe stops: stop, start anew");
    MainCommand slow = {.code = CMD_JOG_SPEED, .speed = 6.0, .acc = 400.0};
    assert_null(main_core_command(&C, &slow));
}

/* --- on the twin: an overrun late in the fastest accepted move near the wall -------------- */

#define TABLE \
    "[system]\nreaction = service\ncost_model = fixed\ncost = 10 us\n" \
    "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n" \
    "programs = AxisConfig, Main1, Axis_00, Axis_01, Axis_02, Axis_03, ErrorHandling\n" \
    "[io]\ndriver = twin\ndrive_params = twin/acopos.params\nsafe_stop = path\n"

typedef struct Run {
    int phase; /* 0 motors, 1 ff, 2 to START, 3 fast move, 4 service, 5 done */
    int64_t t_phase, t_service;
    double acc;
    uint64_t moving_cycle; /* the class-#1 cycle the fast move's status first says MOVING */
    int planned, refused;
    double max_ws_excess, bow_m;
} Run;

static Run R;

static void between(PlcRuntime *rt, int64_t t, void *user)
{
    (void)user;
    if (t == 0)
        return;
    MainStatus ms = h_status();
    const Twin *tw = twin_driver_instance();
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
            h_post((MainCommand){.code = CMD_MOVE, .target = {START[0], START[1], START[2]},
                               .acc = 20.0});
            R.phase = 2;
            R.t_phase = t;
        }
        break;
    case 2:
        h_posted_acked();
        if (!H.posted && t - R.t_phase > 4000000 && ms.state == STATE_WAIT) {
            h_post((MainCommand){.code = CMD_MOVE, .target = {TARGET[0], TARGET[1], TARGET[2]},
                               .acc = R.acc});
            R.phase = 3;
            R.t_phase = t;
        }
        break;
    case 3:
        h_posted_acked();
        if (ms.refused)
            R.refused = 1;
        if (ms.state == STATE_MOVING && !R.moving_cycle)
            R.moving_cycle = (uint64_t)(t / 400000);
        if (plc_client_service_mode(rt)) {
            R.phase = 4;
            R.t_service = t;
        } else if (!H.posted && t - R.t_phase > 4000000 && ms.state == STATE_WAIT) {
            R.phase = 5; /* the calibration run: the move ended */
        }
        break;
    case 4: {
        double th[4], dth[4], p[3];
        plant_arm_state(tw->plant, th, dth);
        if (!R.planned && tw->stop_phase == 1) {
            R.planned = 1;   /* FK's bow off the chord along the ramp's joint segment */
            double seg[3];
            for (int i = 0; i < 3; i++)
                seg[i] = tw->sync.v0[i] / P.GearRatio * tw->sync.t_s / 2;
            R.bow_m = fk_segment_bow(&P, th, seg, NULL, 40) / 4.0;
            assert_true(R.bow_m >= 0.0);
        }
        assert_int_equal(kin_forward(&P, th, p, NULL), KIN_OK);
        R.max_ws_excess = fmax(R.max_ws_excess, excess(p));
        if (t - R.t_service > 400000000)
            R.phase = 5;
        break;
    }
    default:
        break;
    }
}

static void run(double acc, uint64_t fault_cycle, double seconds)
{
    char table[1024];
    h_table_with_overrun(table, sizeof table, TABLE, fault_cycle);
    memset(&R, 0, sizeof R);
    R.acc = acc;
    R.max_ws_excess = -INFINITY;
    h_register_io = twin_register;
    h_start(table);
    h_emulate(between, seconds);
}

/* The fastest accepted acceleration to TARGET (Main1's own verdict, to 0.5 m/s^2), a
 * calibration run for the cycle the move starts in, then a 900 us overrun of Main1 at the
 * sample whose ramp ends closest to the wall (this file's computation): the common ramp runs
 * and the TCP stays inside the cylinder up to the ramp's bow off its chord (x 1.2, as
 * test_main1_syncstop) and the tracking error. */
static void test_overrun_late_in_the_fastest_accepted_move(void **state)
{
    (void)state;
    double lo = 20.0, hi = 160.0;
    while (hi - lo > 0.5) {
        double mid = 0.5 * (lo + hi);
        *(core_accepts(mid) ? &lo : &hi) = mid;
    }
    assert_true(hi < 160.0);   /* the rule bites: 160 m/s^2 is refused */
    robot_param_default(&P);
    int k;
    double ex = move_stop_excess(lo, &k);
    assert_true(ex <= 0.0);

    run(lo, 0, 1.5);
    assert_int_equal(R.phase, 5);
    assert_false(R.refused);
    uint64_t c0 = R.moving_cycle;
    h_finish();
    assert_true(c0 > 0);
    /* sample j goes out in the cycle c0 + j; the overrun one cycle later leaves it the last */
    run(lo, c0 + (uint64_t)k + 1, 1.5);
    Run r = R;
    uint64_t syncstops = twin_driver_instance()->stats.syncstop_stops;
    h_finish();
    printf("fastest accepted %.1f m/s^2; overrun at cycle %llu (sample %d, its ramp's end %.2f "
           "mm inside): TCP outside by %.3f mm at most, bow bound %.3f mm\n", lo,
           (unsigned long long)(c0 + k + 1), k, -ex * 1e3, r.max_ws_excess * 1e3, r.bow_m * 1e3);
    assert_int_equal(r.phase, 5);
    assert_true(r.planned && syncstops == 1);
    assert_true(r.max_ws_excess <= 1.2 * r.bow_m + TRACKING_M);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_rule_takes_the_drives),
        cmocka_unit_test(test_fast_move_to_the_wall_refused),
        cmocka_unit_test(test_lower_acc_accepted),
        cmocka_unit_test(test_line_jog_stops_earlier),
        cmocka_unit_test(test_circle_near_the_wall),
        cmocka_unit_test(test_overrun_late_in_the_fastest_accepted_move),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
