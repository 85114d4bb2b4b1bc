/* test_jacobian1.c -- Jacobian1's rates (tasks/Jacobian1.c, jacobian1_rates) along the
 * 80 m/s² reference move against central differences of the inverse kinematics of the plate
 * path: θ̇ from θ(t ± δ), θ̈ from θ̇(t ± δ); an unreachable point gives a status and zeros. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <cmocka.h>

#include "robot/kinematics.h"
#include "robot/path.h"
#include "tasks/model_interface.h"
#include "tests/dynamics/tolerance.h"
#include "tests/support/dynmodel_moves.h"

static void ik_at(const DynMove *mv, double t, double th[3], PathSample *ps)
{
    KinInfo info;
    assert_int_equal(path_eval(&mv->seg, t, ps), PATH_OK);
    assert_int_equal(kin_inverse_raw(mv->P, ps->p, th, &info), KIN_OK);
}

/* Central differences with δ = 1e-5 s: truncation δ²/6 · θ''' with |θ'''| of the move below
 * ~1e5 rad/s³ (jerk ~1e4 m/s³ over ~0.1 m lever) gives < 2e-6 rad/s; rounding 1e-16/δ · |θ|
 * is 1e-11. The tolerances 1e-5 rad/s and 1e-2 rad/s² (the second difference also divides
 * θ̇'s rounding ~1e-11 by δ: 1e-6, and truncation δ²/6 · θ'''' ≤ 2e-3) cover both. */
static void test_rates_match_differences(void **state)
{
    RobotParameter P;
    DynMove mv;
    (void)state;
    robot_param_default(&P);
    assert_int_equal(dynmodel_move_init(&mv, DYN_MOVE_PTP80, &P, 0.0), 0);
    const double d = 1e-5;
    int checked = 0;
    for (double t = 0.01; t < mv.t_move - 0.01; t += 0.01) {
        double tp[3], tm[3], th[3], dth[4], ddth[4], dp_[4], dm_[4];
        PathSample ps, pp, pm;
        ik_at(&mv, t, th, &ps);
        ik_at(&mv, t + d, tp, &pp);
        ik_at(&mv, t - d, tm, &pm);
        double ddp_[4], ddm_[4];
        assert_int_equal(jacobian1_rates(&P, pp.p, pp.v, pp.a, dp_, ddp_), KIN_OK);
        assert_int_equal(jacobian1_rates(&P, pm.p, pm.v, pm.a, dm_, ddm_), KIN_OK);
        assert_int_equal(jacobian1_rates(&P, ps.p, ps.v, ps.a, dth, ddth), KIN_OK);
        for (int i = 0; i < 3; i++) {
            assert_close(dth[i], (tp[i] - tm[i]) / (2 * d), 1e-5);
            assert_close(ddth[i], (dp_[i] - dm_[i]) / (2 * d), 1e-2);
        }
        checked++;
    }
    assert_true(checked > 10);
}

/* A plate position no arm reaches: KIN_UNREACHABLE and zero rates (never a NaN). */
static void test_unreachable_gives_status(void **state)
{
    RobotParameter P;
    double p[3] = {0.0, -5.0, 0.0}, v[3] = {0.1, 0, 0}, a[3] = {0, 0, 0};
    double dth[4] = {9, 9, 9, 7}, ddth[4] = {9, 9, 9, 7};
    (void)state;
    robot_param_default(&P);
    assert_int_equal(jacobian1_rates(&P, p, v, a, dth, ddth), KIN_UNREACHABLE);
    for (int i = 0; i < 3; i++)
        assert_true(dth[i] == 0.0 && ddth[i] == 0.0);
    assert_true(dth[3] == 7 && ddth[3] == 7);   /* the 4th axis is Main1's: untouched */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rates_match_differences),
        cmocka_unit_test(test_unreachable_gives_status),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
