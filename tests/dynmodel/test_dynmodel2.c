/* test_dynmodel2.c -- DynModel2 (thesis "NewDynamic", robot/dynmodel.c on the generated
 * delta_dynmodel2_project + delta_jacobian_velocity + delta_dynmodel1_step): the exact
 * model's holding torque at rest, |Phi| < CONTOL after every cycle of every reference
 * move at 0.4 and 3.2 ms,
 * the torque error that CONTOL implies, CONITER and CONTOL honoured at run time, and the
 * error statuses (never a NaN torque). */
#include "tests/dynmodel/dynmodel_check.h"

static void test_rest_holds_exact_torque(void **state)
{
    RobotParameter P;
    DynModelConfig c;
    DynModelState s;
    DynModelOutput o;
    double tau[4];
    int k, i;
    (void)state;
    robot_param_default(&P);
    dynmodel_config_default(&c, 3.2e-3);
    assert_int_equal(dyn_inverse_dynamics(&P, check_zero, check_zero, check_zero, 0, tau),
                     DYN_OK);
    assert_int_equal(dynmodel_initial(&P, &s, check_zero, check_zero, check_zero, NULL),
                     DYNMODEL_OK);
    for (k = 0; k < 1000; k++) {
        assert_int_equal(dynmodel2_cycle(&P, &c, &s, check_zero, check_zero, check_zero, &o),
                         DYNMODEL_OK);
        for (i = 0; i < 4; i++)
            assert_close(o.tau[i], tau[i], 1e-12); /* one model, evaluated twice */
        assert_int_equal(o.iterations, 0);         /* nothing to project at rest */
    }
}

/* Every cycle ends below CONTOL (no NOT_CONVERGED with the default CONITER = 3), and the
 * torques follow: |Phi| < 1e-10 m^2 leaves a plate position error of about
 * |Phi| / (2 l3) ~ 6e-11 m (sigma ~ 1 on these moves), and torques move by at most
 * ~100 N m per m of plate position on them, so 1e-8 N m bounds the error from the physics
 * (measured: <= 1.7e-10 N m, `make figures`). */
static void test_moves_below_contol(void **state)
{
    RobotParameter P;
    int m, j;
    const double hs[2] = {0.4e-3, 3.2e-3};
    (void)state;
    robot_param_default(&P);
    for (m = DYN_MOVE_PTP80; m < DYN_MOVE_COUNT; m++)
        for (j = 0; j < 2; j++) {
            DynMove mv;
            DynModelConfig c;
            DynStudy s;
            dynmodel_config_default(&c, hs[j]);
            assert_int_equal(dynmodel_move_init(&mv, (DynMoveId)m, &P, 0.0), 0);
            assert_int_equal(study_model(&P, &mv, 2, &c, &s), 0);
            assert_int_equal(s.status, DYNMODEL_OK);
            assert_int_equal(s.not_converged, 0);
            assert_true(s.cycles > 50);
            assert_below(s.res_max, c.contol);
            assert_below(s.err_max, 1e-8);
        }
}

/* The 10 s on the circle: the projection holds |Phi| below CONTOL on every cycle
 * (measured max 9.7e-11 m^2 at 0.4 ms, 4.7e-13 at 3.2 ms), without one NOT_CONVERGED,
 * and the torques stay within the 1e-8 N m that CONTOL implies (derivation above). */
static void test_circle_10_s_below_contol(void **state)
{
    RobotParameter P;
    int j;
    const double hs[2] = {0.4e-3, 3.2e-3};
    (void)state;
    robot_param_default(&P);
    for (j = 0; j < 2; j++) {
        DynMove mv;
        DynModelConfig c;
        DynStudy s;
        dynmodel_config_default(&c, hs[j]);
        assert_int_equal(dynmodel_move_init(&mv, DYN_MOVE_CIRCLE, &P, 10.0), 0);
        assert_int_equal(study_model(&P, &mv, 2, &c, &s), 0);
        assert_int_equal(s.status, DYNMODEL_OK);
        assert_int_equal(s.cycles, lround(10.0 / hs[j]) + 1);
        assert_int_equal(s.not_converged, 0);
        assert_below(s.res_max, c.contol);
        assert_below(s.err_max, 1e-8);
    }
}

/* Run-time CONITER / CONTOL: with CONITER = 0 nothing projects the position, so in
 * motion the Euler error stays above CONTOL: NOT_CONVERGED, still published; a loose
 * CONTOL lets the residual rise to it but not beyond, with fewer iterations. */
static void test_coniter_contol_at_run_time(void **state)
{
    RobotParameter P;
    DynMove mv;
    DynModelConfig c;
    DynStudy tight, loose, none;
    (void)state;
    robot_param_default(&P);
    assert_int_equal(dynmodel_move_init(&mv, DYN_MOVE_PTP160, &P, 0.0), 0);
    dynmodel_config_default(&c, 3.2e-3);
    assert_int_equal(study_model(&P, &mv, 2, &c, &tight), 0);
    c.contol = 1e-6;
    assert_int_equal(study_model(&P, &mv, 2, &c, &loose), 0);
    assert_int_equal(loose.status, DYNMODEL_OK);
    assert_int_equal(loose.not_converged, 0);
    assert_below(loose.res_max, 1e-6);
    assert_true(loose.res_max > tight.res_max);
    c.contol = DYNMODEL_DEFAULT_CONTOL;
    c.coniter = 0;
    c.residual_max = 1.0;
    assert_int_equal(study_model(&P, &mv, 2, &c, &none), 0);
    assert_int_equal(none.status, DYNMODEL_OK);
    assert_true(none.not_converged > none.cycles / 2);
}

/* The iteration count is the bound, not the tolerance: with CONITER = 1 a cycle never
 * reports more than one iteration, and the status says when that was not enough. */
static void test_iterations_bounded(void **state)
{
    RobotParameter P;
    DynMove mv;
    DynModelConfig c;
    DynModelState s;
    DynModelOutput o;
    double th[4], dth[4], ddth[4];
    int k, saw_nc = 0;
    (void)state;
    robot_param_default(&P);
    dynmodel_config_default(&c, 3.2e-3);
    c.coniter = 1;
    c.contol = 1e-20; /* below rounding: never reached */
    assert_int_equal(dynmodel_move_init(&mv, DYN_MOVE_CIRCLE, &P, 0.3), 0);
    assert_int_equal(dynmodel_move_joint(&mv, 0.0, th, dth, ddth), 0);
    assert_int_equal(dynmodel_initial(&P, &s, th, dth, ddth, NULL), DYNMODEL_OK);
    for (k = 0; k * c.h <= mv.t_end; k++) {
        DynModelStatus r;
        assert_int_equal(dynmodel_move_joint(&mv, k * c.h, th, dth, ddth), 0);
        r = dynmodel2_cycle(&P, &c, &s, th, dth, ddth, &o);
        assert_true(r == DYNMODEL_OK || r == DYNMODEL_NOT_CONVERGED);
        assert_true(o.iterations <= 1);
        assert_int_equal(o.valid, 1);
        saw_nc |= r == DYNMODEL_NOT_CONVERGED;
    }
    assert_true(saw_nc);
}

/* Not initialised, or a non-finite input: refused, the state left as it was. */
static void test_state_and_input_errors(void **state)
{
    RobotParameter P;
    DynModelConfig c;
    DynModelState s, before;
    DynModelOutput o;
    double bad[4] = {0.0, NAN, 0.0, 0.0};
    (void)state;
    robot_param_default(&P);
    dynmodel_config_default(&c, 3.2e-3);
    memset(&s, 0, sizeof(s));
    assert_int_equal(dynmodel2_cycle(&P, &c, &s, check_zero, check_zero, check_zero, &o),
                     DYNMODEL_NOT_INITIALISED);
    assert_unpublished(&o);
    assert_int_equal(dynmodel_initial(&P, &s, check_zero, check_zero, check_zero, NULL),
                     DYNMODEL_OK);
    before = s;
    assert_int_equal(dynmodel2_cycle(&P, &c, &s, bad, check_zero, check_zero, &o),
                     DYNMODEL_BAD_INPUT);
    assert_unpublished(&o);
    bad[1] = INFINITY;
    assert_int_equal(dynmodel2_cycle(&P, &c, &s, check_zero, check_zero, bad, &o),
                     DYNMODEL_BAD_INPUT);
    assert_unpublished(&o);
    assert_memory_equal(&s, &before, sizeof(s));
}

/* CONITER outside 0..100 (the loop bound of cyclic code, dynmodel.h) or CONTOL <= 0. */
static void test_config_errors(void **state)
{
    RobotParameter P;
    DynModelConfig c;
    DynModelState s;
    DynModelOutput o;
    const int coniter[2] = {-1, 101};
    int k;
    (void)state;
    robot_param_default(&P);
    assert_int_equal(dynmodel_initial(&P, &s, check_zero, check_zero, check_zero, NULL),
                     DYNMODEL_OK);
    for (k = 0; k < 2; k++) {
        dynmodel_config_default(&c, 3.2e-3);
        c.coniter = coniter[k];
        assert_int_equal(dynmodel2_cycle(&P, &c, &s, check_zero, check_zero, check_zero, &o),
                         DYNMODEL_BAD_CONFIG);
        assert_unpublished(&o);
    }
    dynmodel_config_default(&c, 3.2e-3);
    c.contol = 0.0;
    assert_int_equal(dynmodel2_cycle(&P, &c, &s, check_zero, check_zero, check_zero, &o),
                     DYNMODEL_BAD_CONFIG);
    assert_unpublished(&o);
}

/* A NaN length in the projection's own geometry: BAD_PARAM, not SINGULAR, and the state
 * is not marked diverged. */
static void test_param_error(void **state)
{
    RobotParameter P;
    DynModelConfig c;
    DynModelState s;
    DynModelOutput o;
    (void)state;
    robot_param_default(&P);
    dynmodel_config_default(&c, 3.2e-3);
    assert_int_equal(dynmodel_initial(&P, &s, check_zero, check_zero, check_zero, NULL),
                     DYNMODEL_OK);
    P.l4 = NAN;
    assert_int_equal(dynmodel2_cycle(&P, &c, &s, check_zero, check_zero, check_zero, &o),
                     DYNMODEL_BAD_PARAM);
    assert_unpublished(&o);
    assert_int_equal(s.diverged, 0);
}

/* The type-2 singular pose of test_dynmodel1.c: forearms level with the elbows. */
static void test_singular(void **state)
{
    RobotParameter P;
    DynModelConfig c;
    DynModelState s;
    DynModelOutput o;
    (void)state;
    robot_param_default(&P);
    P.Middle11 = P.Middle12 = 0.04;
    memset(&s, 0, sizeof(s));
    s.p[1] = -P.l4r;
    s.initialised = 1;
    dynmodel_config_default(&c, 3.2e-3);
    assert_int_equal(dynmodel2_cycle(&P, &c, &s, check_zero, check_zero, check_zero, &o),
                     DYNMODEL_SINGULAR);
    assert_unpublished(&o);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rest_holds_exact_torque),
        cmocka_unit_test(test_moves_below_contol),
        cmocka_unit_test(test_circle_10_s_below_contol),
        cmocka_unit_test(test_coniter_contol_at_run_time),
        cmocka_unit_test(test_iterations_bounded),
        cmocka_unit_test(test_state_and_input_errors),
        cmocka_unit_test(test_config_errors),
        cmocka_unit_test(test_param_error),
        cmocka_unit_test(test_singular),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
