/* test_dynmodel1.c -- DynModel1 (thesis "NeWmoving", robot/dynmodel.c on the generated
 * delta_dynmodel1_step): the exact model's holding torque at rest, its torque error along the
 * thesis moves within the measured bounds and of first order in the step, the drift of
 * the unstabilised residual and its removal by Baumgarte, divergence detection, and every
 * error status (never a NaN torque). */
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

/* Measured with the study of tests/dynmodel/dynmodel_study.h (defaults, no divergence
 * bound; the same numbers `make figures` prints) on 2026-12-14: the max torque error against the exact model
 * [N m] at 0.4 ms and 3.2 ms. The bounds add 25 %: the runs are deterministic, the margin
 * only absorbs libm / compiler contraction differences, while any change of the model or
 * the integrator moves these numbers by far more. */
typedef struct MoveBound {
    DynMoveId move;
    double measured04, measured32;
} MoveBound;

static const MoveBound bounds[] = {
    {DYN_MOVE_PTP80, 2.240e-3, 1.849e-2},
    {DYN_MOVE_PTP100, 3.123e-3, 2.590e-2},
    {DYN_MOVE_PTP160, 6.673e-3, 5.533e-2},
    {DYN_MOVE_CIRCLE, 6.403e-3, 4.743e-2},
};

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

static void test_moves_torque_error(void **state)
{
    RobotParameter P;
    size_t k;
    (void)state;
    robot_param_default(&P);
    for (k = 0; k < sizeof(bounds) / sizeof(bounds[0]); k++) {
        DynStudy a, b;
        run(&P, bounds[k].move, 0.4e-3, 0.0, 0.0, &a);
        run(&P, bounds[k].move, 3.2e-3, 0.0, 0.0, &b);
        assert_below(a.err_max, 1.25 * bounds[k].measured04);
        assert_below(b.err_max, 1.25 * bounds[k].measured32);
        /* Explicit Euler is of first order: 8 times the step, about 8 times the error
         * (not from the measurement: a second-order slip would give ~64, a broken
         * update no convergence at all). */
        assert_true(b.err_max / a.err_max > 5.0 && b.err_max / a.err_max < 12.0);
        /* And the error stays small against the torques themselves (< 2 % of peak). */
        assert_below(b.err_max, 0.02 * b.peak);
    }
}

/* Unstabilised, the residual drifts in motion (the reason for DynModel2 and Baumgarte):
 * on the circle it grows about linearly in time. Measured |Phi| after 1 s and 2 s at
 * 0.4 ms: 1.24e-2 and 2.47e-2 m^2. With alpha = beta = 10/s the drift is held: measured
 * |Phi| after 2 s 1.81e-3 m^2 (and still 1.83e-3 at 10 s, `make figures`). Bounds: 25 % margin; the lower bounds make sure the
 * plain model really is unstabilised. */
static void test_drift_and_baumgarte(void **state)
{
    RobotParameter P;
    DynStudy s1, s2, sb;
    (void)state;
    robot_param_default(&P);
    run(&P, DYN_MOVE_CIRCLE, 0.4e-3, 1.0, 0.0, &s1);
    run(&P, DYN_MOVE_CIRCLE, 0.4e-3, 2.0, 0.0, &s2);
    run(&P, DYN_MOVE_CIRCLE, 0.4e-3, 2.0, 10.0, &sb);
    assert_below(s1.res_end, 1.25 * 1.24e-2);
    assert_below(s2.res_end, 1.25 * 2.47e-2);
    assert_true(s2.res_end > 1.5 * s1.res_end);  /* still growing */
    assert_true(s1.res_end > 0.75 * 1.24e-2);
    assert_below(sb.res_end, 1.25 * 1.81e-3);
    assert_below(sb.res_end, s2.res_end / 5.0);
}

/* The 10 s on the circle (the rows of `make figures`, measured on 2026-12-14, 25 %
 * margin as above). Unstabilised at 0.4 ms |Phi| reaches 1.01e-1 m^2 at 10 s (lower bound:
 * the drift is real); with alpha = beta = 10/s it stays at most 1.83e-3 m^2 at 0.4 ms and
 * 1.48e-2 m^2 at 3.2 ms over the whole 10 s; unstabilised at 3.2 ms the drifted plate
 * leaves the 4th-axis shaft range (measured at 6.48 s), which the status says. */
static void test_drift_over_10_s(void **state)
{
    RobotParameter P;
    DynStudy s, b04, b32, s32;
    (void)state;
    robot_param_default(&P);
    run(&P, DYN_MOVE_CIRCLE, 0.4e-3, 10.0, 0.0, &s);
    assert_int_equal(s.cycles, 25001);
    assert_below(s.res_end, 1.25 * 1.01e-1);
    assert_true(s.res_end > 0.75 * 1.01e-1);
    run(&P, DYN_MOVE_CIRCLE, 0.4e-3, 10.0, 10.0, &b04);
    assert_int_equal(b04.cycles, 25001);
    assert_below(b04.res_max, 1.25 * 1.83e-3);
    run(&P, DYN_MOVE_CIRCLE, 3.2e-3, 10.0, 10.0, &b32);
    assert_int_equal(b32.cycles, 3126);
    assert_below(b32.res_max, 1.25 * 1.48e-2);
    run_bounded(&P, DYN_MOVE_CIRCLE, 3.2e-3, 10.0, 0.0, 1.0, &s32);
    assert_int_equal(s32.status, DYNMODEL_OUT_OF_RANGE);
    assert_true(s32.t_fail > 0.75 * 6.48 && s32.t_fail < 1.25 * 6.48);
}

/* The same unstabilised drift with the default divergence bound (0.05 m^2): the model
 * says DIVERGED, and at the task-class steps it does so where the drift passes the bound
 * (measured: after 4.26 s at 0.4 ms, 0.59 s at 3.2 ms; the drift is about linear in time,
 * so the 25 % margin on |Phi| is one on the time too). */
static void test_divergence_on_circle_at_task_steps(void **state)
{
    RobotParameter P;
    DynStudy a, b;
    (void)state;
    robot_param_default(&P);
    run_bounded(&P, DYN_MOVE_CIRCLE, 0.4e-3, 10.0, 0.0, DYNMODEL_DEFAULT_RESIDUAL_MAX, &a);
    run_bounded(&P, DYN_MOVE_CIRCLE, 3.2e-3, 10.0, 0.0, DYNMODEL_DEFAULT_RESIDUAL_MAX, &b);
    assert_int_equal(a.status, DYNMODEL_DIVERGED);
    assert_int_equal(b.status, DYNMODEL_DIVERGED);
    assert_true(a.t_fail > 0.75 * 4.26 && a.t_fail < 1.25 * 4.26);
    assert_true(b.t_fail > 0.75 * 0.59 && b.t_fail < 1.25 * 0.59);
    assert_below(a.res_max, DYNMODEL_DEFAULT_RESIDUAL_MAX); /* published only below it */
    assert_below(b.res_max, DYNMODEL_DEFAULT_RESIDUAL_MAX);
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

static void test_config_and_state_errors(void **state)
{
    RobotParameter P;
    DynModelConfig c = config(0.4e-3), bad;
    DynModelState s;
    DynModelOutput o;
    (void)state;
    robot_param_default(&P);
    memset(&s, 0, sizeof(s));
    assert_int_equal(dynmodel1_cycle(&P, &c, &s, check_zero, check_zero, check_zero, &o),
                     DYNMODEL_NOT_INITIALISED);
    assert_unpublished(&o);
    assert_int_equal(dynmodel_initial(&P, &s, check_zero, check_zero, check_zero, NULL),
                     DYNMODEL_OK);
    bad = c;
    bad.h = 0.0;
    assert_int_equal(dynmodel1_cycle(&P, &bad, &s, check_zero, check_zero, check_zero, &o),
                     DYNMODEL_BAD_CONFIG);
    bad = c;
    bad.alpha = NAN;
    assert_int_equal(dynmodel1_cycle(&P, &bad, &s, check_zero, check_zero, check_zero, &o),
                     DYNMODEL_BAD_CONFIG);
    bad = c;
    bad.beta = -1.0;
    assert_int_equal(dynmodel1_cycle(&P, &bad, &s, check_zero, check_zero, check_zero, &o),
                     DYNMODEL_BAD_CONFIG);
    bad = c;
    bad.residual_max = 0.0;
    assert_int_equal(dynmodel1_cycle(&P, &bad, &s, check_zero, check_zero, check_zero, &o),
                     DYNMODEL_BAD_CONFIG);
    assert_unpublished(&o);
    P.l3 = NAN; /* an HMI edit gone wrong after Initial */
    assert_int_equal(dynmodel1_cycle(&P, &c, &s, check_zero, check_zero, check_zero, &o),
                     DYNMODEL_BAD_PARAM);
    assert_unpublished(&o);
    /* A NaN or infinite parameter the model does not divide by (a mass, an inertia, a
     * length inside a root) is the parameter set's fault too, not a divergence: the state
     * is not marked, and once the set is repaired the next cycle runs. */
    {
        double *field[3] = {&P.MassTravel, &P.InertiaUnderX, &P.l4};
        int f;
        robot_param_default(&P);
        for (f = 0; f < 3; f++) {
            double keep = *field[f];
            *field[f] = f == 1 ? INFINITY : NAN;
            assert_int_equal(dynmodel1_cycle(&P, &c, &s, check_zero, check_zero, check_zero,
                                             &o), DYNMODEL_BAD_PARAM);
            assert_unpublished(&o);
            assert_int_equal(s.diverged, 0);
            *field[f] = keep;
            assert_int_equal(dynmodel1_cycle(&P, &c, &s, check_zero, check_zero, check_zero,
                                             &o), DYNMODEL_OK);
        }
    }
    assert_string_equal(dynmodel_status_str(DYNMODEL_DIVERGED), "diverged");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rest_holds_exact_torque),
        cmocka_unit_test(test_moves_torque_error),
        cmocka_unit_test(test_drift_and_baumgarte),
        cmocka_unit_test(test_drift_over_10_s),
        cmocka_unit_test(test_divergence_on_circle_at_task_steps),
        cmocka_unit_test(test_divergence_detected),
        cmocka_unit_test(test_non_finite_inputs),
        cmocka_unit_test(test_singular_constraint_jacobian),
        cmocka_unit_test(test_config_and_state_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
