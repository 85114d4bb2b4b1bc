/* test_ida_reference.c -- the independent reference of issue 3: the dynamic models' DAE
 * (theta prescribed, unknowns p, dp, lambda; index-1 Baumgarte form of
 * robot/ida_reference.h) solved by SUNDIALS IDA at tight tolerance along the four thesis
 * reference moves agrees with the exact model (closed-form kinematics, no integration) to
 * 1e-6 of the move's peak torque; and the harness reports its failures. */
#include "tests/dynmodel/dynmodel_check.h"

/* The criterion: 1e-6 relative in torque, relative to the peak |tau| of the move
 * (a sample-wise ratio would be meaningless where a torque crosses zero). */
static void test_moves_agree_with_exact_model(void **state)
{
    RobotParameter P;
    IdaReferenceConfig c;
    int m;
    (void)state;
    robot_param_default(&P);
    ida_reference_config_default(&c);
    for (m = DYN_MOVE_PTP80; m < DYN_MOVE_COUNT; m++) {
        DynMove mv;
        DynStudy s;
        assert_int_equal(dynmodel_move_init(&mv, (DynMoveId)m, &P, 0.0), 0);
        assert_int_equal(study_ida(&P, &mv, 0.4e-3, &c, &s), 0);
        assert_true(s.cycles >= (long)(mv.t_end / 0.4e-3) - 1);
        assert_true(s.peak > 1.0); /* the moves really load the axes */
        assert_below(s.err_max, 1e-6 * s.peak);
        /* The stabilised constraint holds the position level too (in m^2). */
        assert_below(s.res_max, 1e-8);
    }
}

/* Beyond the reference tolerance the agreement degrades gracefully: at rtol 1e-6 the
 * error is still far below DynModel1's (> 1e-3 N m on the same move). */
static void test_loose_tolerance_still_close(void **state)
{
    RobotParameter P;
    IdaReferenceConfig c;
    DynMove mv;
    DynStudy s;
    (void)state;
    robot_param_default(&P);
    ida_reference_config_default(&c);
    c.rtol = 1e-6;
    c.atol_p = 1e-8;
    assert_int_equal(dynmodel_move_init(&mv, DYN_MOVE_PTP160, &P, 0.0), 0);
    assert_int_equal(study_ida(&P, &mv, 3.2e-3, &c, &s), 0);
    assert_below(s.err_max, 1e-4 * s.peak);
}

/* A joint function that fails (the motion leaves its span) ends the solve with a flag. */
static int joint_fails_late(void *ctx, double t, double th[4], double dth[4], double ddth[4])
{
    if (t > 0.01)
        return -1;
    return dynmodel_move_joint(ctx, t, th, dth, ddth);
}

static void test_failures_reported(void **state)
{
    RobotParameter P;
    IdaReferenceConfig c;
    DynMove mv;
    DynModelState st;
    DynModelOutput o;
    double th[4], dth[4], ddth[4];
    IdaReference *r;
    (void)state;
    robot_param_default(&P);
    ida_reference_config_default(&c);
    assert_int_equal(dynmodel_move_init(&mv, DYN_MOVE_PTP80, &P, 0.0), 0);
    assert_int_equal(dynmodel_move_joint(&mv, 0.0, th, dth, ddth), 0);
    assert_int_equal(dynmodel_initial(&P, &st, th, dth, ddth, NULL), DYNMODEL_OK);
    r = ida_reference_create(&P, joint_fails_late, &mv, 0.0, st.p, st.dp, &c);
    assert_non_null(r);
    assert_int_equal(ida_reference_advance(r, 0.005, &o, NULL, NULL), 0);
    assert_int_equal(o.valid, 1);
    assert_true(ida_reference_advance(r, 0.05, &o, NULL, NULL) != 0);
    assert_true(ida_reference_steps(r) > 0);
    ida_reference_destroy(r);
    /* A start the model refuses (shaft out of range) gives no integrator at all. */
    P.Middle11 = P.Middle12 = 0.2;
    assert_null(ida_reference_create(&P, dynmodel_move_joint, &mv, 0.0, st.p, st.dp, &c));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_moves_agree_with_exact_model),
        cmocka_unit_test(test_loose_tolerance_still_close),
        cmocka_unit_test(test_failures_reported),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
