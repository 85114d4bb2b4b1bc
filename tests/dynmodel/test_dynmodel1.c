/* test_dynmodel1.c -- DynModel1 (thesis "NeWmoving", robot/dynmodel.c on the generated
 * delta_dynmodel1_step): the exact model's holding torque at rest; along the thesis moves
 * the torque error and the drift of the unstabilised residual of first order in the step
 * (bounds from explicit Euler, not from a measurement), the drift held by Baumgarte,
 * divergence detected at the bound, and every error status (never a NaN torque). */
#include "tests/dynmodel/dynmodel_check.h"

static DynModelConfig config(double h)
{
    DynModelConfig c;
    dynmodel_config_default(&c, h);
    return c;
}

/* At rest in home nothing accelerates: every cycle over 10 s gives the exact model's
 * holding torque (the same model evaluated without integration; equal to rounding) and
 * |Phi| stays at rounding level (measured 1.8e-16 m^2 throughout, `make figures`), at
 * 0.4 ms (25,000 cycles) and at 3.2 ms (3,125 cycles). */
static void test_rest_holds_exact_torque(void **state)
{
    RobotParameter P;
    double tau[4], hs[2] = {0.4e-3, 3.2e-3};
    long k, n;
    int i, j;
    (void)state;
    robot_param_default(&P);
    assert_int_equal(dyn_inverse_dynamics(&P, check_zero, check_zero, check_zero, 0, tau),
                     DYN_OK);
    for (j = 0; j < 2; j++) {
        DynModelConfig c = config(hs[j]);
        DynModelState s;
        DynModelOutput o;
        n = lround(10.0 / hs[j]);
        assert_int_equal(dynmodel_initial(&P, &s, check_zero, check_zero, check_zero, NULL),
                         DYNMODEL_OK);
        for (k = 0; k < n; k++) {
            assert_int_equal(dynmodel1_cycle(&P, &c, &s, check_zero, check_zero, check_zero,
                                             &o), DYNMODEL_OK);
            assert_int_equal(o.valid, 1);
            for (i = 0; i < 4; i++)
                assert_close(o.tau[i], tau[i], 1e-12);
            assert_below(o.residual, 1e-14);
        }
        assert_int_equal(s.steps, n);
    }
}

/* DynModel1 along move id for t_end (0: the move's default span) with the given bound. */
static void run_bounded(const RobotParameter *P, DynMoveId id, double h, double t_end,
                        double alpha, double residual_max, DynStudy *st)
{
    DynMove mv;
    DynModelConfig c = config(h);
    c.residual_max = residual_max;
    c.alpha = c.beta = alpha;
    assert_int_equal(dynmodel_move_init(&mv, id, P, t_end), 0);
    assert_int_equal(study_model(P, &mv, 1, &c, st), 0);
}

static void run(const RobotParameter *P, DynMoveId id, double h, double t_end, double alpha,
                DynStudy *st)
{
    run_bounded(P, id, h, t_end, alpha, 1.0, st); /* measure the drift, do not stop at it */
    assert_int_equal(st->status, DYNMODEL_OK);
}

/* The bounds below come from the integrator, not from a measurement. DynModel1 is explicit
 * Euler, of first order: its global error is e(h) = C h (1 + k h + O(h^2)), so
 *   - halving the step halves the error: r = e(2h) / e(h) = 2 (1 + 2 eps) / (1 + eps) with
 *     eps = k h the second-order part at h; the band |r - 2| <= 0.1 (5 %) says that the
 *     task-class steps lie in the asymptotic range (eps <= ~2.5 %), and Richardson's test
 *     that they really do: |r - 2| is itself of first order, so it shrinks (ideally by 2)
 *     when the steps halve (|r(h/2) - 2| < 0.75 |r(h) - 2|);
 *   - the error at n h follows from the one at h: e(n h) / e(h) = n (1 + n eps) / (1 + eps),
 *     with eps solved from the measured r. */
#define HALVING_BAND 0.1
#define RICHARDSON_SHRINK 0.75

/* eps at step h from r = e(h) / e(h/2) (the relation above, solved for eps). */
static double second_order_part(double r)
{
    return (r - 2.0) / (2.0 - r / 2.0);
}

/* e(n h) / e(h) predicted from r = e(h) / e(h/2). */
static double predicted_ratio(double r, double n)
{
    double eps = second_order_part(r);
    return n * (1.0 + n * eps) / (1.0 + eps);
}

static void assert_first_order(double r_fine, double r_coarse)
{
    assert_true(fabs(r_coarse - 2.0) <= HALVING_BAND);
    assert_true(fabs(r_fine - 2.0) <= HALVING_BAND);
    assert_true(fabs(r_fine - 2.0) < RICHARDSON_SHRINK * fabs(r_coarse - 2.0));
}

static const DynMoveId thesis_moves[] = {DYN_MOVE_PTP80, DYN_MOVE_PTP100, DYN_MOVE_PTP160,
                                         DYN_MOVE_CIRCLE};
#define N_MOVES (sizeof(thesis_moves) / sizeof(thesis_moves[0]))

/* The max torque error against the exact model on every thesis move halves with the step:
 * 0.1 -> 0.2 -> 0.4 ms (the fast task class). */
static void test_torque_error_halves_with_step(void **state)
{
    RobotParameter P;
    size_t k;
    (void)state;
    robot_param_default(&P);
    for (k = 0; k < N_MOVES; k++) {
        DynStudy s01, s02, s04;
        run(&P, thesis_moves[k], 0.1e-3, 0.0, 0.0, &s01);
        run(&P, thesis_moves[k], 0.2e-3, 0.0, 0.0, &s02);
        run(&P, thesis_moves[k], 0.4e-3, 0.0, 0.0, &s04);
        assert_first_order(s02.err_max / s01.err_max, s04.err_max / s02.err_max);
    }
}

/* The 3.2 ms error (the slow task class) from the 0.4 ms one by the step ratio 8 and the
 * second-order part eps seen between 0.2 and 0.4 ms. Upper bound: the prediction plus
 * 2 % for the next term, (8 eps)^2, which stays below 2 % while eps <= 1.8 % (asserted
 * first: else 3.2 ms would be outside the range the prediction holds in). Lower bound:
 * 0.85 * 8, not from the method: the
 * coarse grid samples the error curve only every 3.2 ms and may miss its peak by the
 * curve's change over half a step (on the circle at 16 rad/s about 10 % of the peak).
 * And the error stays small against the torques themselves (< 2 % of peak). */
static void test_torque_error_at_3_2_ms_from_0_4_ms(void **state)
{
    RobotParameter P;
    size_t k;
    (void)state;
    robot_param_default(&P);
    for (k = 0; k < N_MOVES; k++) {
        DynStudy s02, s04, s32;
        double r, ratio;
        run(&P, thesis_moves[k], 0.2e-3, 0.0, 0.0, &s02);
        run(&P, thesis_moves[k], 0.4e-3, 0.0, 0.0, &s04);
        run(&P, thesis_moves[k], 3.2e-3, 0.0, 0.0, &s32);
        r = s04.err_max / s02.err_max;
        assert_true(fabs(second_order_part(r)) <= 0.018);
        ratio = s32.err_max / s04.err_max;
        assert_true(ratio <= 1.02 * predicted_ratio(r, 8.0));
        assert_true(ratio >= 0.85 * 8.0);
        assert_below(s32.err_max, 0.02 * s32.peak);
    }
}

/* Unstabilised, the residual drifts in motion (the reason for DynModel2 and Baumgarte).
 * Per Euler step p += h dp misses the curved constraint by Phi(p + h dp) - Phi(p) -
 * h Phidot = h^2 |d(B - E)/dt|^2 >= 0 (Phi is quadratic in p, Phi_pp = 2 I), and the
 * acceleration-level constraint does not correct a position error: |Phi| ~ h * integral of
 * |d(B - E)/dt|^2 dt, of first order in h and, at the circle's constant speed, linear in t.
 * So on the circle: halving the step halves |Phi| at 1 s, and |Phi| doubles from 1 s to
 * 2 s (both within the halving band: second-order part as for the torques). */
static void test_drift_first_order_in_step_and_linear_in_time(void **state)
{
    RobotParameter P;
    DynStudy a01, a02, a04, b04;
    (void)state;
    robot_param_default(&P);
    run(&P, DYN_MOVE_CIRCLE, 0.1e-3, 1.0, 0.0, &a01);
    run(&P, DYN_MOVE_CIRCLE, 0.2e-3, 1.0, 0.0, &a02);
    run(&P, DYN_MOVE_CIRCLE, 0.4e-3, 1.0, 0.0, &a04);
    run(&P, DYN_MOVE_CIRCLE, 0.4e-3, 2.0, 0.0, &b04);
    assert_first_order(a02.res_end / a01.res_end, a04.res_end / a02.res_end);
    assert_true(fabs(b04.res_end / a04.res_end - 2.0) <= HALVING_BAND);
}

/* With alpha = beta = 10/s the residual obeys Phi'' + 2 alpha Phi' + beta^2 Phi = d(t), d
 * the O(h) defect above: critically damped, time constant 1/alpha = 0.1 s. After 2 s the
 * start transient has decayed by e^-20 and what is left is the forced response, periodic
 * with the circle: the max over 10 s is the max over the first 2 s (1 % for the sampling
 * phase: |Phi| changes by < 1e-3 of itself over one step), while the plain model's
 * residual has grown linearly; and the forced response is O(h): first order in the step
 * (3.2 ms from 0.4 ms by the ratio 8, as the torque error). */
static void test_baumgarte_holds_the_drift(void **state)
{
    RobotParameter P;
    DynStudy b02, b04, b04_2s, b32, plain;
    double r;
    (void)state;
    robot_param_default(&P);
    run(&P, DYN_MOVE_CIRCLE, 0.2e-3, 10.0, 10.0, &b02);
    run(&P, DYN_MOVE_CIRCLE, 0.4e-3, 10.0, 10.0, &b04);
    run(&P, DYN_MOVE_CIRCLE, 0.4e-3, 2.0, 10.0, &b04_2s);
    run(&P, DYN_MOVE_CIRCLE, 3.2e-3, 10.0, 10.0, &b32);
    run(&P, DYN_MOVE_CIRCLE, 0.4e-3, 10.0, 0.0, &plain);
    assert_int_equal(b04.cycles, 25001);
    assert_int_equal(b32.cycles, 3126);
    assert_below(b04.res_max, 1.01 * b04_2s.res_max);
    assert_true(plain.res_end > 2.0 * b04_2s.res_max); /* the plain model kept drifting */
    r = b04.res_max / b02.res_max;
    assert_true(fabs(r - 2.0) <= HALVING_BAND);
    assert_true(b32.res_max / b04.res_max <= 1.02 * predicted_ratio(r, 8.0));
    assert_true(b32.res_max / b04.res_max >= 0.85 * 8.0);
}

/* Unstabilised at 3.2 ms the drift grows without bound until the drifted plate leaves the
 * 4th-axis shaft range, which the status says (no time is asserted: when depends on the
 * path of the drift, which no method bound fixes). */
static void test_drift_leaves_shaft_range_at_3_2_ms(void **state)
{
    RobotParameter P;
    DynStudy s32;
    (void)state;
    robot_param_default(&P);
    run_bounded(&P, DYN_MOVE_CIRCLE, 3.2e-3, 10.0, 0.0, 1.0, &s32);
    assert_int_equal(s32.status, DYNMODEL_OUT_OF_RANGE);
}

/* The first cycle time at which unbounded DynModel1 on move id publishes |Phi| > bound
 * (-1 when none does within t_end). */
static double first_crossing(const RobotParameter *P, DynMoveId id, double h, double t_end,
                             double bound)
{
    DynMove mv;
    DynModelConfig c = config(h);
    DynModelState s;
    DynModelOutput o;
    double th[4], dth[4], ddth[4];
    long k;
    c.residual_max = 1.0;
    assert_int_equal(dynmodel_move_init(&mv, id, P, t_end), 0);
    assert_int_equal(dynmodel_move_joint(&mv, 0.0, th, dth, ddth), 0);
    assert_int_equal(dynmodel_initial(P, &s, th, dth, ddth, NULL), DYNMODEL_OK);
    for (k = 0; k * h <= t_end; k++) {
        assert_int_equal(dynmodel_move_joint(&mv, k * h, th, dth, ddth), 0);
        assert_int_equal(dynmodel1_cycle(P, &c, &s, th, dth, ddth, &o), DYNMODEL_OK);
        if (o.residual > bound)
            return k * h;
    }
    return -1.0;
}

/* The same unstabilised drift with the default divergence bound (0.05 m^2): the model says
 * DIVERGED exactly at the cycle where |Phi| first passes the bound (the specification of
 * residual_max; the same arithmetic run without the bound finds that cycle), publishes
 * only below it, and -- the drift being of first order in h -- at half the step it gets
 * there at about twice the time (halving band as above). */
static void test_divergence_on_circle_at_task_steps(void **state)
{
    RobotParameter P;
    const double hs[3] = {0.4e-3, 0.8e-3, 3.2e-3};
    double t[3];
    int j;
    (void)state;
    robot_param_default(&P);
    for (j = 0; j < 3; j++) {
        DynStudy a;
        run_bounded(&P, DYN_MOVE_CIRCLE, hs[j], 10.0, 0.0, DYNMODEL_DEFAULT_RESIDUAL_MAX, &a);
        assert_int_equal(a.status, DYNMODEL_DIVERGED);
        t[j] = first_crossing(&P, DYN_MOVE_CIRCLE, hs[j], 10.0, DYNMODEL_DEFAULT_RESIDUAL_MAX);
        assert_true(t[j] > 0.0);
        assert_true(a.t_fail == t[j]);
        assert_below(a.res_max, DYNMODEL_DEFAULT_RESIDUAL_MAX); /* published only below it */
    }
    assert_true(fabs(t[0] / t[1] - 2.0) <= HALVING_BAND);
}

/* A step far beyond the task class (20 ms on the 16 g move): the residual passes the
 * bound, the status says so, the torques are not published and the state stays marked
 * until Initial resets it. */
static void test_divergence_detected(void **state)
{
    RobotParameter P;
    DynMove mv;
    DynModelConfig c = config(20e-3);
    DynModelState s;
    DynModelOutput o;
    double th[4], dth[4], ddth[4];
    DynModelStatus r = DYNMODEL_OK;
    int k;
    (void)state;
    robot_param_default(&P);
    assert_int_equal(dynmodel_move_init(&mv, DYN_MOVE_PTP160, &P, 0.0), 0);
    assert_int_equal(dynmodel_move_joint(&mv, 0.0, th, dth, ddth), 0);
    assert_int_equal(dynmodel_initial(&P, &s, th, dth, ddth, NULL), DYNMODEL_OK);
    for (k = 0; k * c.h <= mv.t_end && r == DYNMODEL_OK; k++) {
        assert_int_equal(dynmodel_move_joint(&mv, k * c.h, th, dth, ddth), 0);
        r = dynmodel1_cycle(&P, &c, &s, th, dth, ddth, &o);
    }
    assert_int_equal(r, DYNMODEL_DIVERGED);
    assert_unpublished(&o);
    assert_true(o.residual > c.residual_max);
    assert_int_equal(s.diverged, 1);
    assert_int_equal(dynmodel1_cycle(&P, &c, &s, th, dth, ddth, &o), DYNMODEL_DIVERGED);
    assert_unpublished(&o);
    assert_int_equal(dynmodel_initial(&P, &s, th, check_zero, check_zero, NULL), DYNMODEL_OK);
    assert_int_equal(dynmodel1_cycle(&P, &c, &s, th, check_zero, check_zero, &o),
                     DYNMODEL_OK);
}

static void test_non_finite_inputs(void **state)
{
    RobotParameter P;
    DynModelConfig c = config(0.4e-3);
    DynModelState s, before;
    DynModelOutput o;
    double bad[4] = {0.0, 0.0, 0.0, 0.0};
    const double vals[3] = {NAN, INFINITY, -INFINITY};
    int i, w;
    (void)state;
    robot_param_default(&P);
    assert_int_equal(dynmodel_initial(&P, &s, check_zero, check_zero, check_zero, NULL),
                     DYNMODEL_OK);
    before = s;
    for (w = 0; w < 3; w++)
        for (i = 0; i < 4; i++) {
            bad[i] = vals[w];
            assert_int_equal(dynmodel1_cycle(&P, &c, &s, bad, check_zero, check_zero, &o),
                             DYNMODEL_BAD_INPUT);
            assert_unpublished(&o);
            assert_int_equal(dynmodel1_cycle(&P, &c, &s, check_zero, bad, check_zero, &o),
                             DYNMODEL_BAD_INPUT);
            assert_int_equal(dynmodel1_cycle(&P, &c, &s, check_zero, check_zero, bad, &o),
                             DYNMODEL_BAD_INPUT);
            assert_unpublished(&o);
            bad[i] = 0.0;
        }
    assert_memory_equal(&s, &before, sizeof(s)); /* a refused cycle leaves the state */
}

/* The plate level with the elbows: all three forearms horizontal, so Phi_p (rows 2 d_i^T)
 * has rank 2 -- the type-2 singularity. The short shaft makes that pose valid for the 4th
 * axis so that the singularity, not the shaft range, is what the model meets. */
static void singular_setup(RobotParameter *P, DynModelState *s)
{
    robot_param_default(P);
    P->Middle11 = P->Middle12 = 0.04; /* |D - A| = 0.05 lies in [0.04, 0.08] */
    memset(s, 0, sizeof(*s));
    s->p[1] = -P->l4r; /* elbow height at theta = 0 */
    s->initialised = 1;
}

static void test_singular_constraint_jacobian(void **state)
{
    RobotParameter P;
    DynModelConfig c = config(0.4e-3);
    DynModelState s, before;
    DynModelOutput o;
    (void)state;
    singular_setup(&P, &s);
    before = s;
    assert_int_equal(dynmodel1_cycle(&P, &c, &s, check_zero, check_zero, check_zero, &o),
                     DYNMODEL_SINGULAR);
    assert_unpublished(&o);
    assert_memory_equal(&s, &before, sizeof(s));
    assert_int_equal(s.diverged, 0);
    assert_int_equal(dynmodel_evaluate(&P, 0.0, 0.0, check_zero, check_zero, check_zero,
                                       s.p, s.dp, &o), DYNMODEL_SINGULAR);
    assert_unpublished(&o);
}

/* No consistent state yet: refused until Initial, nothing published. */
static void test_not_initialised(void **state)
{
    RobotParameter P;
    DynModelConfig c = config(0.4e-3);
    DynModelState s;
    DynModelOutput o;
    (void)state;
    robot_param_default(&P);
    memset(&s, 0, sizeof(s));
    assert_int_equal(dynmodel1_cycle(&P, &c, &s, check_zero, check_zero, check_zero, &o),
                     DYNMODEL_NOT_INITIALISED);
    assert_unpublished(&o);
}

/* Each field of the configuration outside its range (dynmodel.h) is refused. */
static void test_config_errors(void **state)
{
    RobotParameter P;
    DynModelConfig c = config(0.4e-3), bad[4];
    DynModelState s;
    DynModelOutput o;
    int k;
    (void)state;
    robot_param_default(&P);
    assert_int_equal(dynmodel_initial(&P, &s, check_zero, check_zero, check_zero, NULL),
                     DYNMODEL_OK);
    for (k = 0; k < 4; k++)
        bad[k] = c;
    bad[0].h = 0.0;
    bad[1].alpha = NAN;
    bad[2].beta = -1.0;
    bad[3].residual_max = 0.0;
    for (k = 0; k < 4; k++) {
        assert_int_equal(dynmodel1_cycle(&P, &bad[k], &s, check_zero, check_zero, check_zero,
                                         &o), DYNMODEL_BAD_CONFIG);
        assert_unpublished(&o);
    }
    assert_string_equal(dynmodel_status_str(DYNMODEL_DIVERGED), "diverged");
}

/* A NaN divisor after Initial (an HMI edit gone wrong) is BAD_PARAM; so is a NaN or
 * infinite parameter the model does not divide by (a mass, an inertia, a length inside a
 * root): the parameter set's fault, not a divergence. The state is not marked, and once
 * the set is repaired the next cycle runs. */
static void test_param_errors(void **state)
{
    RobotParameter P;
    DynModelConfig c = config(0.4e-3);
    DynModelState s;
    DynModelOutput o;
    double *field[4];
    int f;
    (void)state;
    robot_param_default(&P);
    assert_int_equal(dynmodel_initial(&P, &s, check_zero, check_zero, check_zero, NULL),
                     DYNMODEL_OK);
    field[0] = &P.l3;
    field[1] = &P.MassTravel;
    field[2] = &P.InertiaUnderX;
    field[3] = &P.l4;
    for (f = 0; f < 4; f++) {
        double keep = *field[f];
        *field[f] = f == 2 ? INFINITY : NAN;
        assert_int_equal(dynmodel1_cycle(&P, &c, &s, check_zero, check_zero, check_zero, &o),
                         DYNMODEL_BAD_PARAM);
        assert_unpublished(&o);
        assert_int_equal(s.diverged, 0);
        *field[f] = keep;
        assert_int_equal(dynmodel1_cycle(&P, &c, &s, check_zero, check_zero, check_zero, &o),
                         DYNMODEL_OK);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rest_holds_exact_torque),
        cmocka_unit_test(test_torque_error_halves_with_step),
        cmocka_unit_test(test_torque_error_at_3_2_ms_from_0_4_ms),
        cmocka_unit_test(test_drift_first_order_in_step_and_linear_in_time),
        cmocka_unit_test(test_baumgarte_holds_the_drift),
        cmocka_unit_test(test_drift_leaves_shaft_range_at_3_2_ms),
        cmocka_unit_test(test_divergence_on_circle_at_task_steps),
        cmocka_unit_test(test_divergence_detected),
        cmocka_unit_test(test_non_finite_inputs),
        cmocka_unit_test(test_singular_constraint_jacobian),
        cmocka_unit_test(test_not_initialised),
        cmocka_unit_test(test_config_errors),
        cmocka_unit_test(test_param_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
