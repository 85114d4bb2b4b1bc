/* test_exact_at.c -- dyn_inverse_dynamics_at, the exact model from a known plate state
 * (delta_exact_inverse_at): the MODEL.md vectors and the four reference moves fed as Main1
 * feeds it (p, v, a of the path sample, the angles by inverse kinematics, their cos and sin)
 * agree with dyn_inverse_dynamics; and every status, tau untouched on failure. */
#include "tests/dynamics/model_vectors.h"
#include "tests/support/dynmodel_moves.h"
#include "tests/support/reference.h"
#include "robot/dynamics.h"
#include "robot/kinematics.h"
#include "robot/path.h"

/* MODEL.md: "a correct implementation matches them to 1e-9 relative" (to the vector's
 * largest torque, as test_exact_vectors). */
#define VECTOR_RTOL 1e-9

/* The two paths evaluate the same formula (one symbolic model, exact.py) from inputs that
 * agree to rounding: p of the path against the forward kinematics of its inverse
 * kinematics, v and a against the plate rates solved through dPhi/dp, both ~1e-15
 * relative; the cos/sin are the same libm calls. A relative input error d moves tau by at
 * most cond * d, cond ~ 1/sigma ~ 3.5 for the plate solve (sigma >= 0.29 in the default
 * workspace, status.py), and the ~2,000 rounded operations of each kernel, summed in
 * another order (one joint cse against one per stage), add up to ~1e3 eps ~ 2e-13 in the
 * worst case (measured: below 1e-14). 1e-12 relative to the sample's largest torque keeps
 * a margin of 5 over that bound and is still 1e3 below the MODEL.md tolerance. */
#define AGREE_RTOL 1e-12

static const double zero[4] = {0.0, 0.0, 0.0, 0.0};

static double max_abs(const double *x, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; i++)
        m = fmax(m, fabs(x[i]));
    return m;
}

static void cos_sin(const double theta[4], double c[4], double s[4])
{
    int i;
    for (i = 0; i < 4; i++) {
        c[i] = cos(theta[i]);
        s[i] = sin(theta[i]);
    }
}

/* Both paths at one state; returns |tau_at - tau| / max |tau|. */
static double compare(const RobotParameter *P, const double th[4], const double dth[4],
                      const double ddth[4], const double p[3], const double v[3],
                      const double a[3], int friction, double tau_at[4])
{
    double c[4], s[4], tau[4], d[4];
    int i;
    cos_sin(th, c, s);
    assert_int_equal(dyn_inverse_dynamics(P, th, dth, ddth, friction, tau), DYN_OK);
    assert_int_equal(dyn_inverse_dynamics_at(P, c, s, dth, ddth, p, v, a, friction, tau_at),
                     DYN_OK);
    for (i = 0; i < 4; i++)
        d[i] = tau_at[i] - tau[i];
    return max_abs(d, 4) / max_abs(tau, 4);
}

/* The vectors give theta, dtheta, ddtheta; the plate state comes from the hand-written
 * lift (kin_forward, the 3x3 inverse of dPhi/dp), not from the generated kernel. */
static void test_vectors(void **state)
{
    MvRecord rec[MV_MAX];
    RobotParameter P;
    DynLift L;
    int n, k, i;
    double worst = 0.0;
    (void)state;
    robot_param_default(&P);
    n = mv_load(rec, MV_MAX);
    if (n < 0)
        fail_msg("cannot read %s (set MODEL_VECTORS)", MV_PATH_DEFAULT);
    assert_true(n >= 7);
    for (k = 0; k < n; k++) {
        double tau[4], rel;
        assert_int_equal(dyn_lift(&P, rec[k].theta, rec[k].dtheta, rec[k].ddtheta, &L), DYN_OK);
        rel = compare(&P, rec[k].theta, rec[k].dtheta, rec[k].ddtheta, L.q + 4, L.qd + 4,
                      L.qdd + 4, rec[k].friction, tau);
        assert_below(rel, AGREE_RTOL);
        worst = fmax(worst, rel);
        for (i = 0; i < 4; i++)
            assert_close(tau[i], rec[k].tau[i], VECTOR_RTOL * max_abs(rec[k].tau, 4));
    }
    print_message("%d MODEL.md vectors, max |dtau|/|tau| %.2g\n", n, worst);
}

/* One move sampled every class-#1 cycle, as Main1 feeds it: the path sample's p, v, a and
 * kin_joint_acceleration's angles and rates (dynmodel_move_joint, the 4th axis its own
 * profile). Friction on, as Main1 calls it. Returns the largest relative difference. */
static double sample_move(const RobotParameter *P, DynMoveId id, int *samples)
{
    DynMove mv;
    double t, worst = 0.0;
    assert_int_equal(dynmodel_move_init(&mv, id, P, 0.0), 0);
    *samples = 0;
    for (t = 0.0; t <= mv.t_end; t += REF_CYCLE_S) {
        PathSample ps;
        double th[4], dth[4], ddth[4], tau[4];
        assert_int_equal(path_eval(&mv.seg, t, &ps), PATH_OK);
        assert_int_equal(dynmodel_move_joint(&mv, t, th, dth, ddth), 0);
        worst = fmax(worst, compare(P, th, dth, ddth, ps.p, ps.v, ps.a, 1, tau));
        ++*samples;
    }
    return worst;
}

static void test_reference_moves(void **state)
{
    static const DynMoveId moves[] = {DYN_MOVE_PTP80, DYN_MOVE_PTP100, DYN_MOVE_PTP160,
                                      DYN_MOVE_CIRCLE};
    RobotParameter P;
    size_t k;
    (void)state;
    robot_param_default(&P);
    for (k = 0; k < sizeof moves / sizeof moves[0]; k++) {
        int n;
        double rel = sample_move(&P, moves[k], &n);
        print_message("%-40s %5d samples, max |dtau|/|tau| %.2g\n",
                      dynmodel_move_name(moves[k]), n, rel);
        assert_true(n > 100); /* the move was sampled, not skipped */
        assert_below(rel, AGREE_RTOL);
    }
}

/* A plate state that belongs to theta (dyn_lift at rest in home unless said). */
typedef struct AtState {
    double c[4], s[4], dth[4], ddth[4], p[3], pd[3], pdd[3];
} AtState;

static void at_state(const RobotParameter *P, AtState *x)
{
    DynLift L;
    int i;
    memset(x, 0, sizeof *x);
    cos_sin(zero, x->c, x->s);
    assert_int_equal(dyn_lift(P, zero, zero, zero, &L), DYN_OK);
    for (i = 0; i < 3; i++)
        x->p[i] = L.q[4 + i];
}

/* Calls the model: the status, and tau untouched unless DYN_OK (then finite). */
static void expect_at(const RobotParameter *P, const AtState *x, DynStatus want)
{
    double tau[4] = {7.0, 7.0, 7.0, 7.0};
    int i;
    DynStatus got = dyn_inverse_dynamics_at(P, x->c, x->s, x->dth, x->ddth, x->p, x->pd,
                                            x->pdd, 1, tau);
    if (got != want)
        fail_msg("status %d (%s), expected %d (%s)", got, dyn_status_str(got), want,
                 dyn_status_str(want));
    for (i = 0; i < 4; i++)
        assert_true(want == DYN_OK ? isfinite(tau[i]) : tau[i] == 7.0);
}

/* A non-finite value in any entry of any of the seven inputs. */
static void test_non_finite_inputs(void **state)
{
    static const double bad[] = {NAN, INFINITY, -INFINITY};
    RobotParameter P;
    AtState x;
    size_t b;
    int f, i;
    (void)state;
    robot_param_default(&P);
    at_state(&P, &x);
    expect_at(&P, &x, DYN_OK);
    for (b = 0; b < sizeof bad / sizeof bad[0]; b++)
        for (f = 0; f < 7; f++) {
            int n = f < 4 ? 4 : 3;
            for (i = 0; i < n; i++) {
                AtState y = x;
                double *g[7] = {y.c, y.s, y.dth, y.ddth, y.p, y.pd, y.pdd};
                g[f][i] = bad[b];
                expect_at(&P, &y, DYN_BAD_INPUT);
            }
        }
}

static void test_parameters_out_of_range(void **state)
{
    RobotParameter P;
    AtState x;
    (void)state;
    robot_param_default(&P);
    at_state(&P, &x);
    P.l3 = -0.8;
    expect_at(&P, &x, DYN_BAD_PARAM);
    robot_param_default(&P);
    P.GearRatioAxis4 = 0.0;
    expect_at(&P, &x, DYN_BAD_PARAM);
    robot_param_default(&P);
    P.MassTravel = NAN; /* not checked up front: caught on the non-finite torque */
    expect_at(&P, &x, DYN_BAD_PARAM);
    robot_param_default(&P);
    P.l4 = NAN; /* makes sigma NaN: the kernel's DELTA_NOT_FINITE, blamed on the set */
    expect_at(&P, &x, DYN_BAD_PARAM);
}

/* At home |D - A| = 0.6745 m (test_exact_errors): shafts of 0.3 + 0.3 m or a part of 0.7 m
 * do not fit. The same verdict as dyn_inverse_dynamics. */
static void test_shaft_out_of_range(void **state)
{
    RobotParameter P;
    AtState x;
    double tau[4];
    (void)state;
    robot_param_default(&P);
    at_state(&P, &x);
    P.Middle11 = P.Middle12 = 0.3;
    expect_at(&P, &x, DYN_SHAFT_RANGE);
    assert_int_equal(dyn_inverse_dynamics(&P, zero, zero, zero, 1, tau), DYN_SHAFT_RANGE);
    robot_param_default(&P);
    P.Middle11 = 0.7;
    expect_at(&P, &x, DYN_SHAFT_RANGE);
}

/* Forearms all horizontal (l4r = 0, l3 = RAD + l4 - lmitt, p = 0): dPhi/dp has rows in the
 * xz-plane, sigma = 0 exactly. 1 mm lower, l3 lengthened to close there, it is regular. */
static void test_singular(void **state)
{
    RobotParameter P;
    AtState x;
    (void)state;
    robot_param_default(&P);
    P.l4r = 0.0;
    P.l3 = P.RAD + P.l4 - P.lmitt;
    P.Middleheight = 0.6; /* keep the shaft in range at p = 0: |D - A| = 0.57 */
    memset(&x, 0, sizeof x);
    cos_sin(zero, x.c, x.s);
    expect_at(&P, &x, DYN_SINGULAR);
    x.p[1] = -1e-3;
    P.l3 = sqrt(0.5 * 0.5 + 1e-6);
    expect_at(&P, &x, DYN_OK);
}

/* Finite but huge rates overflow the quadratic velocity terms. */
static void test_overflow(void **state)
{
    RobotParameter P;
    AtState x;
    int i;
    (void)state;
    robot_param_default(&P);
    at_state(&P, &x);
    for (i = 0; i < 4; i++)
        x.dth[i] = 1e200;
    expect_at(&P, &x, DYN_OVERFLOW);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vectors),
        cmocka_unit_test(test_reference_moves),
        cmocka_unit_test(test_non_finite_inputs),
        cmocka_unit_test(test_parameters_out_of_range),
        cmocka_unit_test(test_shaft_out_of_range),
        cmocka_unit_test(test_singular),
        cmocka_unit_test(test_overflow),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
