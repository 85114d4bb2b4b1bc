/* test_kinematics.c -- forward/inverse kinematics against MODEL.md and its test vectors,
 * round trips over the whole workspace and joint box, and every error status. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>
#include <setjmp.h>
#include <cmocka.h>
#include "robot/kinematics.h"
#include "tests/support/reference.h"

/* shared/vectors/model-vectors.json, "kinematics": independent implementation of
 * MODEL.md with the default parameters; MODEL.md says a correct one matches to 1e-9. */
static const double vec_p[6][3] = {
    {0.23374321209671103, -0.7562167319126173, 0.21707959653786033},
    {0.09189555709145783, -0.848548941863043, -0.11108181135771052},
    {-0.27031396946286484, -0.6693205176053791, -0.19908179186693645},
    {-0.36739707788074644, -0.6742030966498747, -0.11381358937997028},
    {0.0022215738262318374, -0.8432210946022634, -0.3446237600990683},
    {-0.11282055421764527, -0.6586363670872412, -0.09846660663912754},
};
static const double vec_theta[6][3] = {
    {0.04218189377079096, 0.27663107624661265, 0.9157969461616409},
    {0.6785986143978047, 0.285109418457572, 0.5472220238775396},
    {0.6357174363510429, 0.5273733139862076, -0.4220357232157248},
    {0.5714904407425845, 0.8055497955292448, -0.4160116162677392},
    {1.138573967115244, 0.38438342558864713, 0.391228719902994},
    {0.2583793695931176, 0.15888154734960036, -0.25890577795933645},
};

static RobotParameter P;

static int setup(void **state)
{
    (void)state;
    robot_param_default(&P);
    return 0;
}

static void test_home(void **state)
{
    double theta[3] = {0, 0, 0}, p[3];
    KinInfo info;
    (void)state;
    assert_int_equal(kin_forward(&P, theta, p, &info), KIN_OK);
    /* MODEL.md: home is (0, -0.6545, 0) to 4 decimals; the vectors give it to 1e-9 */
    assert_true(fabs(p[0]) < REF_HOME_ROUNDING_M && fabs(p[2]) < REF_HOME_ROUNDING_M);
    assert_true(fabs(p[1] - REF_HOME_Y_MODEL_M) < REF_HOME_ROUNDING_M);
    assert_true(fabs(p[1] - (-0.6544997998398399)) < REF_VECTOR_TOL);
    /* closed form: virtual elbow at radius RAD+l4-lmitt, height -l4r */
    assert_true(fabs(p[1] - (-P.l4r - sqrt(P.l3 * P.l3 - 0.5 * 0.5))) < 1e-12);
}

static void test_vectors(void **state)
{
    int k, i;
    (void)state;
    for (k = 0; k < 6; k++) {
        double theta[3], p[3];
        KinInfo info;
        assert_int_equal(kin_inverse(&P, vec_p[k], theta, &info), KIN_OK);
        assert_int_equal(kin_forward(&P, vec_theta[k], p, &info), KIN_OK);
        for (i = 0; i < 3; i++) {
            assert_true(fabs(theta[i] - vec_theta[k][i]) < REF_VECTOR_TOL);
            assert_true(fabs(p[i] - vec_p[k][i]) < REF_VECTOR_TOL);
        }
    }
}

/* FK(IK(p)) = p to 1e-12 m on a grid over the whole default workspace cylinder:
 * 25 x 25 points across the disc (those inside it) on 17 levels of y. */
static void test_fk_ik_round_trip_workspace(void **state)
{
    int ix, iz, iy, i, n = 0;
    double R = P.WorkspaceRadius;
    (void)state;
    for (iy = 0; iy <= 16; iy++) {
        for (ix = 0; ix <= 24; ix++) {
            for (iz = 0; iz <= 24; iz++) {
                double p[3], theta[3], q[3];
                KinInfo info;
                p[0] = -R + 2.0 * R * ix / 24.0;
                p[2] = -R + 2.0 * R * iz / 24.0;
                p[1] = P.WorkspaceYMin + (P.WorkspaceYMax - P.WorkspaceYMin) * iy / 16.0;
                if (kin_workspace_check(&P, p) != KIN_OK)
                    continue;
                assert_int_equal(kin_inverse(&P, p, theta, &info), KIN_OK);
                assert_int_equal(kin_forward(&P, theta, q, &info), KIN_OK);
                for (i = 0; i < 3; i++)
                    assert_true(fabs(q[i] - p[i]) < 1e-12);
                n++;
            }
        }
    }
    assert_true(n > 5000); /* the grid really covered the cylinder */
}

/* IK(FK(theta)) = theta over the joint box [ThetaMin, ThetaMax]^3 wherever FK has a
 * solution (the reachable part of the box), to 1e-10 rad. */
static void test_ik_fk_round_trip_joint_box(void **state)
{
    int a, b, c, i, n = 0;
    const int N = 20;
    (void)state;
    for (a = 0; a <= N; a++)
        for (b = 0; b <= N; b++)
            for (c = 0; c <= N; c++) {
                double th[3], p[3], back[3];
                KinInfo info;
                th[0] = P.ThetaMin + (P.ThetaMax - P.ThetaMin) * a / N;
                th[1] = P.ThetaMin + (P.ThetaMax - P.ThetaMin) * b / N;
                th[2] = P.ThetaMin + (P.ThetaMax - P.ThetaMin) * c / N;
                if (kin_forward(&P, th, p, &info) != KIN_OK)
                    continue;
                /* raw: at the box edges rounding may put theta 1 ulp past a limit */
                assert_int_equal(kin_inverse_raw(&P, p, back, &info), KIN_OK);
                for (i = 0; i < 3; i++)
                    assert_true(fabs(back[i] - th[i]) < 1e-10);
                n++;
            }
    assert_true(n > 1000);
}

static void test_passive_angles(void **state)
{
    double theta[3] = {0, 0, 0}, p[3];
    KinPassive pa[3];
    KinInfo info;
    int i;
    (void)state;
    assert_int_equal(kin_forward(&P, theta, p, &info), KIN_OK);
    assert_int_equal(kin_passive(&P, theta, p, pa), KIN_OK);
    for (i = 0; i < 3; i++) {
        /* home: forearm in the arm plane, from E=(0,-l4r,RAD+l4) down to B=(0,y,lmitt):
         * no lateral tilt, elevation atan2(-(y+l4r), l4+RAD-lmitt) */
        assert_true(fabs(pa[i].beta1) < 1e-12);
        assert_true(fabs(pa[i].psi - atan2(-(p[1] + P.l4r), P.RAD + P.l4 - P.lmitt)) < 1e-12);
        assert_true(fabs(pa[i].beta2 - pa[i].psi) < 1e-12);
    }
    /* off-centre: B - E reconstructed from the angles has length l3 and lies on B */
    for (i = 0; i < 6; i++) {
        int k;
        assert_int_equal(kin_passive(&P, vec_theta[i], vec_p[i], pa), KIN_OK);
        for (k = 0; k < 3; k++) {
            double E[3], B[3], d[3];
            kin_elbow(&P, vec_theta[i][k], E);
            d[0] = P.l3 * sin(pa[k].beta1);
            d[1] = -P.l3 * cos(pa[k].beta1) * sin(pa[k].psi);
            d[2] = -P.l3 * cos(pa[k].beta1) * cos(pa[k].psi);
            kin_to_arm(k, vec_p[i], B);
            B[2] += P.lmitt;
            assert_true(fabs(E[0] + d[0] - B[0]) < 1e-9);
            assert_true(fabs(E[1] + d[1] - B[1]) < 1e-9);
            assert_true(fabs(E[2] + d[2] - B[2]) < 1e-9);
            assert_true(fabs(pa[k].beta2 - (pa[k].psi - vec_theta[i][k])) < 1e-15);
        }
    }
}

/* |B - E| - l3 of arm i straight from MODEL.md, independent of kin_elbow/kin_to_arm: arm
 * i at alpha = i 2pi/3, x' = x cos a - z sin a, z' = x sin a + z cos a,
 * E = (0, -l4 sin t - l4r cos t, RAD + l4 cos t - l4r sin t), B = (x', y, z' + lmitt). */
static double closure_residual(const RobotParameter *Q, int i, const double p[3], double t)
{
    double a = i * 2.0 * acos(-1.0) / 3.0;
    double x = p[0] * cos(a) - p[2] * sin(a), z = p[0] * sin(a) + p[2] * cos(a);
    double ey = -Q->l4 * sin(t) - Q->l4r * cos(t), ez = Q->RAD + Q->l4 * cos(t) - Q->l4r * sin(t);
    double d[3] = {x, p[1] - ey, z + Q->lmitt - ez};
    return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - Q->l3;
}

/* An edited set is the set the kinematics use: with the plate radius lmitt 5 mm larger,
 * IK's angles close MODEL.md's loop with the edited radius (1e-9 m: the closed form is
 * exact to rounding, ~1e-15 m) and the default set's angles do not (each attachment
 * point moves by 5 mm, far above 1e-4 m). */
static void test_edited_set_closes_the_loop(void **state)
{
    const double p[3] = {0.1, -0.75, 0.05};
    RobotParameter Q = P;
    double t_edit[3], t_def[3];
    int i;
    (void)state;
    Q.lmitt = 0.055;
    assert_int_equal(kin_inverse(&Q, p, t_edit, NULL), KIN_OK);
    assert_int_equal(kin_inverse(&P, p, t_def, NULL), KIN_OK);
    for (i = 0; i < 3; i++) {
        assert_true(fabs(closure_residual(&Q, i, p, t_edit[i])) < 1e-9);
        assert_true(fabs(closure_residual(&Q, i, p, t_def[i])) > 1e-4);
    }
}

/* A smooth path inside the workspace: p(t) = c + A sin(w t + phi), per axis. */
static void path_at(int seed, double t, double p[3], double v[3], double a[3])
{
    static const double c[3] = {0.02, -0.76, -0.03};
    static const double A[3] = {0.2, 0.1, 0.22};
    int i;
    for (i = 0; i < 3; i++) {
        double w = 1.0 + 0.7 * i + 0.31 * seed, ph = 0.4 * seed + 1.3 * i;
        p[i] = c[i] + A[i] * sin(w * t + ph);
        v[i] = A[i] * w * cos(w * t + ph);
        a[i] = -A[i] * w * w * sin(w * t + ph);
    }
}

static double rel_err3(const double *x, const double *ref)
{
    double num = 0, den = 0;
    int i;
    for (i = 0; i < 3; i++) {
        num += (x[i] - ref[i]) * (x[i] - ref[i]);
        den += ref[i] * ref[i];
    }
    return sqrt(num / den);
}

/* Inverse Jacobian and acceleration kinematics against central differences of IK along
 * the path. Step h = 1e-4 s: the truncation error of the 3-point formulas is
 * h^2/6 |theta'''| and h^2/12 |theta''''| (~1e-9 relative here), the rounding error
 * eps/h and eps/h^2 (~1e-12 and ~1e-8): both well below the 1e-6 required. */
static void test_jacobian_vs_finite_differences(void **state)
{
    int seed, k;
    const double h = 1e-4;
    (void)state;
    for (seed = 0; seed < 8; seed++) {
        for (k = 0; k < 25; k++) {
            double t = 0.13 * k, p[3], v[3], a[3], pm[3], pp[3], dummy[3];
            double th[3], dth[3], ddth[3], thm[3], thp[3], fd_v[3], fd_a[3];
            KinInfo info;
            int i;
            path_at(seed, t, p, v, a);
            path_at(seed, t - h, pm, dummy, dummy);
            path_at(seed, t + h, pp, dummy, dummy);
            assert_int_equal(kin_joint_acceleration(&P, p, v, a, th, dth, ddth, &info), KIN_OK);
            assert_int_equal(kin_inverse(&P, pm, thm, &info), KIN_OK);
            assert_int_equal(kin_inverse(&P, pp, thp, &info), KIN_OK);
            for (i = 0; i < 3; i++) {
                fd_v[i] = (thp[i] - thm[i]) / (2 * h);
                fd_a[i] = (thp[i] - 2 * th[i] + thm[i]) / (h * h);
            }
            assert_true(rel_err3(dth, fd_v) < 1e-6);
            assert_true(rel_err3(ddth, fd_a) < 1e-6);
            /* kin_joint_velocity gives the same rates */
            {
                double th2[3], dth2[3];
                assert_int_equal(kin_joint_velocity(&P, p, v, th2, dth2, &info), KIN_OK);
                for (i = 0; i < 3; i++)
                    assert_true(dth2[i] == dth[i]);
            }
        }
    }
}

static void test_bad_input(void **state)
{
    double nan3[3] = {NAN, 0, 0}, inf3[3] = {0, INFINITY, 0}, ok[3] = {0, -0.7, 0};
    double out[3], out2[3], out3[3];
    KinPassive pa[3];
    KinInfo info;
    (void)state;
    assert_int_equal(kin_forward(&P, nan3, out, &info), KIN_BAD_INPUT);
    assert_int_equal(kin_inverse(&P, inf3, out, &info), KIN_BAD_INPUT);
    assert_int_equal(kin_inverse_raw(&P, nan3, out, &info), KIN_BAD_INPUT);
    assert_int_equal(kin_joint_velocity(&P, ok, nan3, out, out2, &info), KIN_BAD_INPUT);
    assert_int_equal(kin_joint_acceleration(&P, ok, ok, inf3, out, out2, out3, &info),
                     KIN_BAD_INPUT);
    assert_int_equal(kin_passive(&P, nan3, ok, pa), KIN_BAD_INPUT);
    assert_int_equal(kin_passive(&P, ok, inf3, pa), KIN_BAD_INPUT);
    assert_int_equal(kin_workspace_check(&P, nan3), KIN_BAD_INPUT);
}

/* Finite inputs at the edge of the double range give a status, never a NaN: a plate
 * 1e200 m away (its squares overflow) is unreachable; plate speeds of 1e300 m/s overflow
 * the joint rates, ~|v|/(l4) and ~|v|^2/(l3 l4), so they are refused as bad input. */
static void test_huge_inputs(void **state)
{
    double far[3] = {0.0, -1e200, 0.0}, p[3] = {0.0, -0.7, 0.0}, zero[3] = {0, 0, 0};
    double fast[3] = {1e300, 1e300, 0.0}, theta[3], dth[3], ddth[3];
    KinInfo info;
    (void)state;
    assert_int_equal(kin_inverse_raw(&P, far, theta, &info), KIN_UNREACHABLE);
    assert_int_equal(info.arm, 1);
    assert_int_equal(kin_inverse(&P, far, theta, &info), KIN_UNREACHABLE);
    assert_int_equal(kin_joint_acceleration(&P, p, fast, zero, theta, dth, ddth, &info),
                     KIN_BAD_INPUT);
    assert_int_equal(info.arm, 0);
    fast[0] = fast[1] = 1e160; /* the velocities fit, the accelerations (~v^2) do not */
    assert_int_equal(kin_joint_velocity(&P, p, fast, theta, dth, &info), KIN_OK);
    assert_true(isfinite(dth[0]) && isfinite(dth[1]) && isfinite(dth[2]));
    assert_int_equal(kin_joint_acceleration(&P, p, fast, zero, theta, dth, ddth, &info),
                     KIN_BAD_INPUT);
}

/* kin_passive refuses a (theta, p) pair that is not one pose: home angles with the plate
 * 1 cm off home leave each forearm about 1 cm (1e-2 relative) longer or shorter than l3. */
static void test_passive_inconsistent(void **state)
{
    double theta[3] = {0, 0, 0}, p[3];
    KinPassive pa[3];
    KinInfo info;
    (void)state;
    assert_int_equal(kin_forward(&P, theta, p, &info), KIN_OK);
    p[1] -= 0.01;
    memset(pa, 0xA5, sizeof pa);
    assert_int_equal(kin_passive(&P, theta, p, pa), KIN_UNREACHABLE);
    {
        unsigned char *c = (unsigned char *)pa;
        size_t k;
        for (k = 0; k < sizeof pa; k++)
            assert_int_equal(c[k], 0xA5); /* untouched */
    }
    p[1] += 0.01 - 1e-9; /* 1e-9 m off: rounding-sized, still one pose */
    assert_int_equal(kin_passive(&P, theta, p, pa), KIN_OK);
}

/* Base-frame point at depth y, a distance r behind arm k (1..3): opposite the arm's
 * radial direction (sin alpha_k, 0, cos alpha_k) of MODEL.md. */
static void behind_arm(int k, double r, double y, double p[3])
{
    double a = (k - 1) * 2.0943951023931954923;
    p[0] = -r * sin(a);
    p[1] = y;
    p[2] = -r * cos(a);
}

/* |B - S| of arm i (0..2) for plate centre p: MODEL.md's closure has a solution only for
 * l3 - L <= |B - S| <= l3 + L, L = |(l4, l4r)| the shoulder-to-elbow distance. */
static double shoulder_to_attachment(int i, const double p[3])
{
    double b[3];
    kin_to_arm(i, p, b);
    b[2] += P.lmitt - P.RAD;
    return sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
}

/* 1.5 m out along +z: beyond arm 1's reach |B - S| <= L + l3 ~ 1.15 m, and arm 1 is
 * checked first; forearms shorter than the virtual elbows' circumradius (0.5 m at home):
 * the three spheres do not meet, which is no one arm's fault. */
static void test_unreachable(void **state)
{
    double far[3] = {0.0, -0.7, 1.5}, theta[3], p[3], v[3] = {0, 0, 0}, dth[3];
    double home[3] = {0, 0, 0};
    RobotParameter shortarm = P;
    KinInfo info;
    (void)state;
    assert_int_equal(kin_inverse(&P, far, theta, &info), KIN_UNREACHABLE);
    assert_int_equal(info.arm, 1);
    assert_int_equal(kin_joint_velocity(&P, far, v, theta, dth, &info), KIN_UNREACHABLE);
    shortarm.l3 = 0.3;
    assert_int_equal(kin_forward(&shortarm, home, p, &info), KIN_UNREACHABLE);
    assert_int_equal(info.arm, 0);
}

/* Each arm named on its own: 0.6 m behind arm k at y = -0.9 its attachment is
 * hypot(0.9, 0.75) = 1.17 m from its shoulder, beyond l3 + L = 1.151 m, while the other
 * two arms see hypot(0.52, 0.9, 0.15) = 1.05 m, within their reach. */
static void test_unreachable_names_each_arm(void **state)
{
    double theta[3], p[3], v[3] = {0, 0, 0}, dth[3], ddth[3], L = hypot(P.l4, P.l4r);
    KinInfo info;
    int k, i;
    (void)state;
    for (k = 1; k <= 3; k++) {
        behind_arm(k, 0.6, -0.9, p);
        for (i = 0; i < 3; i++) {
            double d = shoulder_to_attachment(i, p);
            if (i == k - 1)
                assert_true(d > P.l3 + L);
            else
                assert_true(d < P.l3 + L && d > P.l3 - L);
        }
        info.arm = -1;
        assert_int_equal(kin_inverse_raw(&P, p, theta, &info), KIN_UNREACHABLE);
        assert_int_equal(info.arm, k);
        info.arm = -1;
        assert_int_equal(kin_inverse(&P, p, theta, &info), KIN_UNREACHABLE);
        assert_int_equal(info.arm, k);
        info.arm = -1;
        assert_int_equal(kin_joint_acceleration(&P, p, v, v, theta, dth, ddth, &info),
                         KIN_UNREACHABLE);
        assert_int_equal(info.arm, k);
    }
}

static void test_outside_limits(void **state)
{
    /* Right under the base and high up (0.45 m below it): the arms must swing far upward,
     * theta ~ -0.83 < ThetaMin = -0.70 */
    double high[3] = {0.0, -0.45, 0.0}, theta[3], p[3];
    KinInfo info;
    int k, i;
    (void)state;
    assert_int_equal(kin_inverse_raw(&P, high, theta, &info), KIN_OK);
    assert_true(theta[0] < P.ThetaMin);
    assert_int_equal(kin_inverse(&P, high, theta, &info), KIN_OUTSIDE_LIMITS);
    assert_int_equal(info.arm, 1);
    /* Each arm named on its own: 0.5 m behind arm k at y = -0.9 that arm reaches
     * (|B - S| = hypot(0.9, 0.65) = 1.11 m < l3 + L) only swung far down, past
     * ThetaMax = 1.6, while the other two stay inside the limits. */
    for (k = 1; k <= 3; k++) {
        behind_arm(k, 0.5, -0.9, p);
        assert_int_equal(kin_inverse_raw(&P, p, theta, &info), KIN_OK);
        for (i = 0; i < 3; i++) {
            if (i == k - 1)
                assert_true(theta[i] > P.ThetaMax);
            else
                assert_true(theta[i] > P.ThetaMin && theta[i] < P.ThetaMax);
        }
        info.arm = -1;
        assert_int_equal(kin_inverse(&P, p, theta, &info), KIN_OUTSIDE_LIMITS);
        assert_int_equal(info.arm, k);
    }
}

/* Stretched symmetric pose: every forearm in line with its upper arm, so s.E' = 0.
 * In arm coordinates B - S = (0, y, lmitt - RAD) has length L + l3. */
static void test_singular(void **state)
{
    double L = sqrt(P.l4 * P.l4 + P.l4r * P.l4r), dz = P.lmitt - P.RAD;
    double p[3] = {0, 0, 0}, v[3] = {0, -0.1, 0}, th[3], dth[3];
    KinInfo info;
    KinStatus st;
    (void)state;
    p[1] = -sqrt((L + P.l3) * (L + P.l3) - dz * dz) + 1e-15;
    st = kin_joint_velocity(&P, p, v, th, dth, &info);
    if (st == KIN_UNREACHABLE) { /* rounding put it just outside: step inside */
        p[1] += 1e-14;
        st = kin_joint_velocity(&P, p, v, th, dth, &info);
    }
    assert_int_equal(st, KIN_SINGULAR);
    assert_int_equal(info.arm, 1);
}

/* Each arm named on its own: 0.5 m behind arm k, at the depth where its B - S =
 * (0, y, -0.5 + lmitt - RAD) is L + l3 long, only arm k is stretched; the other two see
 * |B - S| ~ 1.05 m, inside their reach. */
static void test_singular_names_each_arm(void **state)
{
    double L = sqrt(P.l4 * P.l4 + P.l4r * P.l4r), dz = P.lmitt - P.RAD;
    double p[3], v[3] = {0, -0.1, 0}, th[3], dth[3];
    KinInfo info;
    KinStatus st = KIN_OK;
    int k, n;
    (void)state;
    for (k = 1; k <= 3; k++) {
        double r = 0.5, y = -sqrt((L + P.l3) * (L + P.l3) - (r - dz) * (r - dz));
        for (n = 0; n < 4; n++) { /* nudge inside until rounding lets the arm reach */
            behind_arm(k, r, y + 1e-15 + n * 1e-14, p);
            info.arm = -1;
            st = kin_joint_velocity(&P, p, v, th, dth, &info);
            if (st != KIN_UNREACHABLE)
                break;
        }
        assert_int_equal(st, KIN_SINGULAR);
        assert_int_equal(info.arm, k);
    }
}

/* FK with coincident virtual elbows: RAD = lmitt, no offset, all arms straight down. */
static void test_fk_singular_coincident_elbows(void **state)
{
    RobotParameter flat = P;
    double up[3] = {1.5707963267948966, 1.5707963267948966, 1.5707963267948966}, q[3];
    KinInfo info;
    (void)state;
    flat.lmitt = flat.RAD;
    flat.l4r = 0.0;
    assert_int_equal(kin_forward(&flat, up, q, &info), KIN_SINGULAR);
}

/* FK with three distinct but collinear virtual elbows. In arm coordinates a virtual elbow
 * is (0, -L sin u, c + L cos u), u = theta + phi, c = RAD - lmitt. With arms 2 and 3 at the
 * same u, theirs lie on the line z = -(c + L cos u)/2 at height -L sin u (base frame); arm
 * 1 at u1 = pi - u has that height and lies on the line when c - L cos u = -(c + L cos
 * u)/2, i.e. cos u = 3c/L. c = 0.1 m makes that possible. */
static void test_fk_singular_collinear_elbows(void **state)
{
    RobotParameter line = P;
    double L = sqrt(P.l4 * P.l4 + P.l4r * P.l4r), phi = atan2(P.l4r, P.l4), u, th[3], q[3];
    KinInfo info;
    (void)state;
    line.lmitt = P.RAD - 0.1;
    u = acos(3.0 * 0.1 / L);
    th[0] = 3.14159265358979323846 - u - phi;
    th[1] = th[2] = u - phi;
    assert_int_equal(kin_forward(&line, th, q, &info), KIN_SINGULAR);
    /* Just off the line the elbows' circumcircle is far wider than l3: no solution,
     * which is a different failure from the undefined plane of a collinear set. */
    th[0] += 0.01;
    assert_int_equal(kin_forward(&line, th, q, &info), KIN_UNREACHABLE);
}

static void test_workspace(void **state)
{
    double in[3] = {0.3, -0.7, 0.3}, wide[3] = {0.4, -0.7, 0.3};
    double low[3] = {0, -0.95, 0}, high[3] = {0, -0.55, 0};
    (void)state;
    assert_int_equal(kin_workspace_check(&P, in), KIN_OK);           /* r = 0.42 */
    assert_int_equal(kin_workspace_check(&P, wide), KIN_OUTSIDE_WORKSPACE); /* r = 0.5 */
    assert_int_equal(kin_workspace_check(&P, low), KIN_OUTSIDE_WORKSPACE);
    assert_int_equal(kin_workspace_check(&P, high), KIN_OUTSIDE_WORKSPACE);
}

static void test_status_strings(void **state)
{
    (void)state;
    assert_string_equal(kin_status_str(KIN_UNREACHABLE), "unreachable");
    assert_string_equal(kin_status_str(KIN_OUTSIDE_LIMITS), "outside the arm angle limits");
    assert_string_equal(kin_status_str((KinStatus)99), "unknown status");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_home),
        cmocka_unit_test(test_vectors),
        cmocka_unit_test(test_fk_ik_round_trip_workspace),
        cmocka_unit_test(test_ik_fk_round_trip_joint_box),
        cmocka_unit_test(test_passive_angles),
        cmocka_unit_test(test_edited_set_closes_the_loop),
        cmocka_unit_test(test_jacobian_vs_finite_differences),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_huge_inputs),
        cmocka_unit_test(test_passive_inconsistent),
        cmocka_unit_test(test_unreachable),
        cmocka_unit_test(test_unreachable_names_each_arm),
        cmocka_unit_test(test_outside_limits),
        cmocka_unit_test(test_singular),
        cmocka_unit_test(test_singular_names_each_arm),
        cmocka_unit_test(test_fk_singular_coincident_elbows),
        cmocka_unit_test(test_fk_singular_collinear_elbows),
        cmocka_unit_test(test_workspace),
        cmocka_unit_test(test_status_strings),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
