/* test_twin_plant_convergence.c -- the twin's plant integrator (the ERK of robot_plant.c)
 * against the tight reference (CVODE Adams at rtol 1e-12) in closed loop: the four drives
 * follow the 9.6 moves (tests/support/dynmodel_moves.h) on the twin, the TCP of both plants
 * compared at every bus cycle; and the ERK's work per 50 us call (its step counts). */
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
#include "robot/kinematics.h"
#include "tests/support/dynmodel_moves.h"

#define T_BUS 4e-4
#define SETTLE_CYCLES 125 /* 50 ms at home after the brakes open, before the move */

static DriveParamSet dp;
static Twin tw_erk, tw_ref;

typedef struct Run {
    double max_dp_m;      /* max |TCP_erk - TCP_ref| over the run [m] */
    double travel_m;      /* |TCP_ref(end) - TCP_ref(start)| */
    PlantStats st_erk;    /* the ERK plant's counters while the set positions move */
    long calls;           /* plant_step calls while they move */
    int faults;
} Run;

static void params(PlantParams *pp, PlantIntegrator integ, double rtol)
{
    plant_params_default(pp);
    for (int i = 0; i < DRIVE_AXES; i++)
        pp->torque_constant[i] = dp.axis[i].torque_constant;
    pp->integrator = integ;
    pp->rtol = rtol;
}

static void tcp(const Twin *tw, double p[3])
{
    double th[4];
    plant_arm_state(tw->plant, th, NULL);
    assert_int_equal(kin_forward(&tw->pp.robot, th, p, NULL), KIN_OK);
}

static double dist(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

/* Both twins from home: drives on, brakes open, SETTLE_CYCLES at home, then the move's set
 * positions (motor side, r theta(t)) and its exact feed-forward torque (motor side: the arm
 * torque of MODEL.md's inverse dynamics / r), sampled at the bus cycle, then 0.05 s at rest
 * (dynmodel_move's span). */
static void run_move(DynMoveId id, Run *r)
{
    const double home[4] = {0, 0, 0, 0};
    ParseError err;
    char text[PARSE_ERROR_TEXT_MAX];
    PlantParams pe, pr;
    DynMove mv;
    memset(r, 0, sizeof *r);
    if (drive_params_load("twin/acopos.params", &dp, &err) != 0)
        fail_msg("%s", parse_error_text(&err, text, sizeof text));
    params(&pe, PLANT_ERK, PLANT_CVODE_RTOL);
    params(&pr, PLANT_CVODE, PLANT_REFERENCE_RTOL);
    assert_int_equal(twin_init(&tw_erk, &dp, &pe, home, &err), 0);
    assert_int_equal(twin_init(&tw_ref, &dp, &pr, home, &err), 0);
    assert_int_equal(dynmodel_move_init(&mv, id, &pe.robot, 0.0), 0);
    const RobotParameter *P = &pe.robot;
    const double gear[4] = {P->GearRatio, P->GearRatio, P->GearRatio, P->GearRatioAxis4};
    DriveCommand cmd[DRIVE_AXES];
    DriveStatus st[DRIVE_AXES];
    memset(cmd, 0, sizeof cmd);
    for (int i = 0; i < DRIVE_AXES; i++)
        cmd[i].control = DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE;
    long n_move = (long)ceil(mv.t_end / T_BUS), n_moving = (long)floor(mv.t_move / T_BUS);
    double p0[3], pe3[3], pr3[3];
    tcp(&tw_ref, p0);
    PlantStats s0, s1;
    for (long c = 0; c < SETTLE_CYCLES + n_move; c++) {
        if (c == SETTLE_CYCLES)
            plant_stats(tw_erk.plant, &s0);
        if (c == SETTLE_CYCLES + n_moving)
            plant_stats(tw_erk.plant, &s1);
        if (c >= SETTLE_CYCLES) {
            double th[4], dth[4], ddth[4], tau[4];
            assert_int_equal(dynmodel_move_joint(&mv, (double)(c - SETTLE_CYCLES) * T_BUS, th,
                                                 dth, ddth), 0);
            assert_int_equal(dyn_inverse_dynamics(P, th, dth, ddth, 1, tau), DYN_OK);
            for (int i = 0; i < DRIVE_AXES; i++) {
                cmd[i].s_set = gear[i] * th[i];
                cmd[i].torque_load = tau[i];
            }
        }
        twin_bus_cycle(&tw_erk, cmd, st);
        for (int i = 0; i < DRIVE_AXES; i++)
            r->faults += (st[i].status & DRIVE_ST_FAULT) != 0;
        twin_bus_cycle(&tw_ref, cmd, st);
        for (int i = 0; i < DRIVE_AXES; i++)
            r->faults += (st[i].status & DRIVE_ST_FAULT) != 0;
        tcp(&tw_erk, pe3);
        tcp(&tw_ref, pr3);
        r->max_dp_m = fmax(r->max_dp_m, dist(pe3, pr3));
    }
    r->travel_m = dist(pr3, p0);
    r->st_erk = s1;
    r->st_erk.steps -= s0.steps;
    r->st_erk.rhs_evals -= s0.rhs_evals;
    r->st_erk.solver_steps -= s0.solver_steps;
    r->calls = n_moving * TWIN_SAMPLES_PER_BUS;
    twin_free(&tw_erk);
    twin_free(&tw_ref);
}

/* The ERK's local error per 50 us step is ~h^4 |d^4 theta| / 24 ~ 1e-15 rad (robot_plant.c,
 * "Solver choice"); over the ~6000 steps of a move that is ~1e-11 rad, ~1e-11 m at the TCP
 * (0.8 m forearms), and the reference's own error is below rtol 1e-12 per step. The bound
 * 1e-7 m is far below the position errors the 9.6 moves' tests assert (1e-6 .. 1e-4 m,
 * tests/demo, README) and below a resolver count at the TCP (1.7e-5 rad arm side x 0.35 m
 * = 6e-6 m): a difference the drives cannot see. An integrator of order 2 at 50 us does
 * not converge that far (measured: Heun's method moves the 100 m/s^2 move's
 * max_pos_error_m by 10 %). */
#define CONVERGED_M 1e-7

static void check_move(DynMoveId id)
{
    Run r;
    run_move(id, &r);
    print_message("%s: |TCP_erk - TCP_ref| max %.3g m, travel %.3f m; while moving: "
                  "ERK %.3f steps, %.3f rhs per 50 us call\n",
                  dynmodel_move_name(id), r.max_dp_m, r.travel_m,
                  (double)r.st_erk.solver_steps / (double)r.calls,
                  (double)r.st_erk.rhs_evals / (double)r.calls);
    assert_int_equal(r.faults, 0);
    assert_true(r.travel_m > 0.1);          /* the robot really moved */
    assert_true(r.max_dp_m < CONVERGED_M);
    /* Work per call while the set positions move: every call integrates, one fixed step
     * of 50 us each (PLANT_ERK_H = the call); 3 right-hand sides a step (Kutta's 3
     * stages), plus the mode settlements and root finding of the few stick / slip events
     * as the arms break loose at the start: <= 3.2 per call on average. */
    assert_int_equal(r.st_erk.steps, r.calls);
    assert_true(r.st_erk.solver_steps <= r.calls + 100);
    assert_true(r.st_erk.rhs_evals <= 3.2 * (double)r.calls);
}

static void test_ptp100(void **state)
{
    (void)state;
    check_move(DYN_MOVE_PTP100);
}

static void test_ptp160(void **state)
{
    (void)state;
    check_move(DYN_MOVE_PTP160);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ptp100),
        cmocka_unit_test(test_ptp160),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
