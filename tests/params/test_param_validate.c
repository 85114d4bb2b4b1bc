/* test_param_validate.c -- every rule of robot_param_validate: the defaults pass, and each
 * rejection names its field. Thresholds come from MODEL.md's geometry computed here
 * independently (closure |B - E| = l3, shaft |D - A|), not from the validator's output. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>
#include <time.h>
#include <cmocka.h>
#include <valgrind/valgrind.h>
#include "params/param_file.h"

/* Rejects P naming field "section.key" (err.section, err.key) with a reason containing
 * `reason`; a validator error has no file and no line (the loader adds them). The code:
 * a value wrong by itself (not finite, a sign) or one that does not fit the others. */
static void expect_reject(const RobotParameter *P, const char *field, const char *reason)
{
    ParseError err;
    char got[2 * PARSE_ERROR_NAME_MAX + 2];
    memset(&err, 0, sizeof(err));
    if (robot_param_validate(P, &err) == 0)
        fail_msg("accepted, expected a rejection naming %s", field);
    snprintf(got, sizeof(got), "%s.%s", err.section, err.key);
    if (strcmp(got, field) != 0 || strstr(err.reason, reason) == NULL)
        fail_msg("expected %s / '%s', got field '%s': %s", field, reason, got, err.reason);
    assert_int_equal(err.line, 0);
    assert_string_equal(err.file, "");
    assert_true(err.code == PARSE_ERR_VALUE || err.code == PARSE_ERR_INVALID);
    /* The sign checks are about one value; "finite" too. */
    if (strstr(reason, "> 0") || strstr(reason, ">= 0") || strcmp(reason, "finite") == 0)
        assert_int_equal(err.code, PARSE_ERR_VALUE);
    else
        assert_int_equal(err.code, PARSE_ERR_INVALID);
}

static void expect_accept(const RobotParameter *P)
{
    ParseError err;
    if (robot_param_validate(P, &err) != 0)
        fail_msg("rejected: %s.%s: %s", err.section, err.key, err.reason);
    assert_int_equal(err.code, PARSE_OK);
}

/* |B - E|^2 - l3^2 of arm 1 (alpha = 0, arm frame = base frame) for a plate point in its
 * plane (x = 0), straight from MODEL.md: E = S + l4 a(theta) + l4r n(theta),
 * B = p + (0, 0, R_B). */
static double arm1_closure(const RobotParameter *P, double y, double z, double th)
{
    double ey = -P->l4 * sin(th) - P->l4r * cos(th);
    double ez = P->RAD + P->l4 * cos(th) - P->l4r * sin(th);
    return (y - ey) * (y - ey) + (z + P->lmitt - ez) * (z + P->lmitt - ez) - P->l3 * P->l3;
}

/* The root of the closure with the elbow radially outward (largest z' of E), by a scan
 * over the arm's range and bisection to double precision. */
static double arm1_theta(const RobotParameter *P, double y, double z)
{
    const double step = 1e-3;
    double best = NAN, best_ez = -INFINITY, t;
    for (t = -3.1; t < 3.1; t += step) {
        double lo = t, hi = t + step, ez;
        int k;
        if ((arm1_closure(P, y, z, lo) > 0) == (arm1_closure(P, y, z, hi) > 0))
            continue;
        for (k = 0; k < 60; k++) {
            double mid = 0.5 * (lo + hi);
            if ((arm1_closure(P, y, z, mid) > 0) == (arm1_closure(P, y, z, lo) > 0))
                lo = mid;
            else
                hi = mid;
        }
        ez = P->RAD + P->l4 * cos(lo) - P->l4r * sin(lo);
        if (ez > best_ez) {
            best_ez = ez;
            best = lo;
        }
    }
    return best;
}

static void test_defaults_pass_quickly(void **state)
{
    RobotParameter P;
    clock_t t0;
    double cpu;
    (void)state;
    robot_param_default(&P);
    t0 = clock();
    expect_accept(&P);
    cpu = (double)(clock() - t0) / CLOCKS_PER_SEC;
    /* Budget: well under 50 ms (about 5 ms natively). CPU time, so a loaded machine is
     * fair; valgrind runs some 50 times slower, so it is not held to the budget. */
    if (!RUNNING_ON_VALGRIND)
        assert_true(cpu < 0.050);
    assert_int_equal(robot_param_validate(&P, NULL), 0); /* err may be NULL */
}

static void test_non_finite(void **state)
{
    RobotParameter P;
    (void)state;
    robot_param_default(&P);
    P.RAD = NAN;
    expect_reject(&P, "geometry.RAD", "finite");
    robot_param_default(&P);
    P.MassLoad = INFINITY;
    expect_reject(&P, "masses.MassLoad", "finite");
    robot_param_default(&P);
    P.l4r = -INFINITY; /* an offset may be negative, never infinite */
    expect_reject(&P, "geometry.l4r", "finite");
    robot_param_default(&P);
    P.ThetaMax = NAN;
    expect_reject(&P, "limits.ThetaMax", "finite");
}

static void test_masses_positive(void **state)
{
    RobotParameter P;
    (void)state;
    robot_param_default(&P);
    P.MassTravel = 0.0;
    expect_reject(&P, "masses.MassTravel", "> 0");
    robot_param_default(&P);
    P.MassUpperarm = -0.95;
    expect_reject(&P, "masses.MassUpperarm", "> 0");
}

static void test_lengths_positive(void **state)
{
    RobotParameter P;
    (void)state;
    robot_param_default(&P);
    P.l4 = 0.0;
    expect_reject(&P, "geometry.l4", "> 0");
    robot_param_default(&P);
    P.l1 = -0.1;
    expect_reject(&P, "geometry.l1", "> 0");
    robot_param_default(&P);
    P.WorkspaceRadius = 0.0;
    expect_reject(&P, "workspace.WorkspaceRadius", "> 0");
}

static void test_inertias_nonnegative(void **state)
{
    RobotParameter P;
    (void)state;
    robot_param_default(&P);
    P.Iloady = -1e-6;
    expect_reject(&P, "inertias.Iloady", ">= 0");
    robot_param_default(&P);
    P.MotorInertia = -1.9e-4;
    expect_reject(&P, "drives.MotorInertia", ">= 0");
    robot_param_default(&P);
    P.Iloady = 0.0; /* zero is allowed: a point-mass payload */
    expect_accept(&P);
}

static void test_ratios_speeds_torques(void **state)
{
    RobotParameter P;
    (void)state;
    robot_param_default(&P);
    P.GearRatio = 0.0;
    expect_reject(&P, "drives.GearRatio", "> 0");
    robot_param_default(&P);
    P.MotorSpeedMax = -1.0;
    expect_reject(&P, "limits.MotorSpeedMax", "> 0");
    robot_param_default(&P);
    P.FrictionTorque2 = -0.1;
    expect_reject(&P, "friction.FrictionTorque2", ">= 0");
    robot_param_default(&P);
    P.FrictionCoulomb = 0.0; /* no Coulomb friction is a valid model */
    expect_accept(&P);
    /* A torque limit of 0 N m is no valid limit: no axis could move (it used to pass, a
     * torque being only >= 0). */
    robot_param_default(&P);
    P.MotorTorqueMax = 0.0;
    expect_reject(&P, "limits.MotorTorqueMax", "> 0 N m");
    robot_param_default(&P);
    P.MotorTorqueMax = 1e-3; /* N m: tiny but a limit */
    expect_accept(&P);
}

static void test_theta_order(void **state)
{
    RobotParameter P;
    (void)state;
    robot_param_default(&P);
    P.ThetaMin = P.ThetaMax;
    expect_reject(&P, "limits.ThetaMin", "below limits.ThetaMax");
    robot_param_default(&P);
    P.ThetaMin = 2.0;
    expect_reject(&P, "limits.ThetaMin", "below limits.ThetaMax");
}

static void test_friction_breakpoints(void **state)
{
    RobotParameter P;
    (void)state;
    robot_param_default(&P);
    P.FrictionSpeed2 = P.FrictionSpeed1;
    expect_reject(&P, "friction.FrictionSpeed2", "increase strictly");
    robot_param_default(&P);
    P.FrictionSpeed3 = 300.0; /* below FrictionSpeed2 = 400 */
    expect_reject(&P, "friction.FrictionSpeed3", "increase strictly");
}

static void test_workspace_bounds(void **state)
{
    RobotParameter P;
    (void)state;
    robot_param_default(&P);
    P.WorkspaceYMin = P.WorkspaceYMax;
    expect_reject(&P, "workspace.WorkspaceYMin", "below workspace.WorkspaceYMax");
    robot_param_default(&P);
    P.WorkspaceYMax = 0.0; /* the base plate itself */
    expect_reject(&P, "workspace.WorkspaceYMax", "below the base");
}

static void test_mass_centres_on_their_bodies(void **state)
{
    RobotParameter P;
    (void)state;
    robot_param_default(&P);
    P.l4center = P.l4 + 0.01;
    expect_reject(&P, "geometry.l4center", "upper arm");
    robot_param_default(&P);
    P.Middle11center = P.Middle11 + 0.01;
    expect_reject(&P, "geometry.Middle11center", "upper shaft part");
    robot_param_default(&P);
    P.Middle12center = P.Middle12 + 0.01;
    expect_reject(&P, "geometry.Middle12center", "lower shaft part");
    robot_param_default(&P);
    P.lspring = 0.5 * P.l3 + 0.01; /* the two springs would cross */
    expect_reject(&P, "geometry.lspring", "forearm");
}

/* At home the virtual elbows lie on a circle of radius RAD + l4 - lmitt = 0.5 m at
 * y = -l4r, so the three forearm spheres meet only for l3 > 0.5 m. */
static void test_home_unreachable(void **state)
{
    RobotParameter P;
    (void)state;
    robot_param_default(&P);
    P.l3 = 0.49;
    expect_reject(&P, "geometry.l3", "home position");
    /* Plate as large as base plus arm: all three virtual elbows coincide. */
    robot_param_default(&P);
    P.lmitt = P.RAD + P.l4;
    expect_reject(&P, "geometry.lmitt", "singular");
}

/* R = 0.9 m: at the top rim opposite arm 1, (0, -0.6, -0.9), the forearm root
 * B - S is 1.21 m from the shoulder, beyond l3 + sqrt(l4^2 + l4r^2) = 1.151 m. */
static void test_workspace_unreachable(void **state)
{
    RobotParameter P;
    (void)state;
    robot_param_default(&P);
    P.WorkspaceRadius = 0.9;
    assert_true(hypot(-0.6, -0.9 + P.lmitt - P.RAD) > P.l3 + hypot(P.l4, P.l4r));
    expect_reject(&P, "workspace.WorkspaceRadius", "unreachable by arm");
    /* Lower bottom, narrow cylinder: the bottom centre (0, -1.17, 0) is
     * hypot(1.17, 0.15) = 1.180 m from each shoulder, beyond 1.151 m, while the lowest
     * side level above it (y = -1.10, r = 0.05) is at most 1.12 m away. */
    robot_param_default(&P);
    P.WorkspaceYMin = -1.17;
    P.WorkspaceRadius = 0.05;
    assert_true(hypot(-1.17, P.lmitt - P.RAD) > P.l3 + hypot(P.l4, P.l4r));
    P.ThetaMax = 3.0;
    expect_reject(&P, "workspace.WorkspaceYMin", "unreachable by arm");
}

/* The bottom rim point opposite arm 1, (0, YMin, -R), and the top rim point on its side,
 * (0, YMax, R), bound the arm-1 angle (MODEL.md: the defaults fit in [-0.70, 1.60]).
 * Limits 0.01 rad inside those physical angles must be rejected, limits 1e-4 rad
 * outside them accepted (the scan samples these rim points exactly). */
static void test_workspace_outside_limits(void **state)
{
    RobotParameter P;
    double th_low, th_high;
    (void)state;
    robot_param_default(&P);
    th_low = arm1_theta(&P, P.WorkspaceYMin, -P.WorkspaceRadius);
    th_high = arm1_theta(&P, P.WorkspaceYMax, P.WorkspaceRadius);
    assert_true(th_low > 1.5 && th_low < P.ThetaMax);   /* arm far down */
    assert_true(th_high < -0.6 && th_high > P.ThetaMin); /* arm up */

    P.ThetaMax = th_low - 0.01;
    expect_reject(&P, "limits.ThetaMax", "needs arm");
    P.ThetaMax = th_low + 1e-4;
    expect_accept(&P);

    robot_param_default(&P);
    P.ThetaMin = th_high + 0.01;
    expect_reject(&P, "limits.ThetaMin", "needs arm");
    P.ThetaMax = 1.0;
    expect_reject(&P, "limits.ThetaMax", "needs arm"); /* the first point wins, a side point */
}

/* The smallest arm-1 angle lies inside the top disc, in the arm's symmetry plane x = 0
 * (MODEL.md is mirror-symmetric in x'), between the samples of the validator's grid:
 * golden-section search for it over z here, then limits 1e-7 rad either side of it must
 * decide. A validator that only compared samples would miss it by ~3e-4 rad. */
static void test_limit_between_samples(void **state)
{
    RobotParameter P;
    const double g = 0.5 * (sqrt(5.0) - 1.0);
    double a, b, th_min;
    int k;
    (void)state;
    robot_param_default(&P);
    a = 0.0;
    b = P.WorkspaceRadius;
    for (k = 0; k < 80; k++) {
        double c = b - g * (b - a), d = a + g * (b - a);
        if (arm1_theta(&P, P.WorkspaceYMax, c) < arm1_theta(&P, P.WorkspaceYMax, d))
            b = d;
        else
            a = c;
    }
    th_min = arm1_theta(&P, P.WorkspaceYMax, 0.5 * (a + b));
    /* An interior minimum of the disc, not its rim. */
    assert_true(0.5 * (a + b) < P.WorkspaceRadius - 0.005);
    assert_true(th_min < arm1_theta(&P, P.WorkspaceYMax, P.WorkspaceRadius) - 1e-4);

    P.ThetaMin = th_min + 1e-7;
    expect_reject(&P, "limits.ThetaMin", "needs arm");
    P.ThetaMin = th_min - 1e-7;
    expect_accept(&P);
}

/* A workspace whose top disc touches the inner reach sphere of every arm at its centre:
 * RAD = lmitt (the shoulder circle centred on the axis), l4r = 0, so at (0, -(l3 - l4), 0)
 * each forearm folds straight back onto its upper arm: d(closure)/d(theta) = 0, the
 * inverse Jacobian is singular. Dyadic numbers make that exact in floating point; every
 * other point of the cylinder lies strictly between the inner and outer reach spheres. */
static void test_workspace_singular(void **state)
{
    RobotParameter P;
    (void)state;
    robot_param_default(&P);
    P.RAD = 0.0625;
    P.lmitt = 0.0625;
    P.l4 = 0.25;
    P.l4r = 0.0;
    P.l4center = 0.125;
    P.l3 = 0.75;
    P.WorkspaceYMax = -0.5;
    P.WorkspaceYMin = -0.75;
    P.WorkspaceRadius = 0.25;
    P.ThetaMin = -2.0;
    P.ThetaMax = 2.0;
    P.Middle11 = P.Middle12 = 0.45; /* |D - A| in [0.52, 0.81] m */
    P.Middle11center = P.Middle12center = 0.2;
    expect_reject(&P, "workspace.WorkspaceYMax", "singular");
    P.WorkspaceYMax = -0.5 - 1.0 / 64; /* just below the fold: regular everywhere */
    expect_accept(&P);
}

/* Shaft |D - A| over the default cylinder (MODEL.md body 6): A = (0, 0.05, 0),
 * D = p + (0, 0.03, 0); nearest at the top centre, |h| = 0.62 m; farthest on the bottom
 * rim, hypot(0.45, 0.94) = 1.0422 m. Limits 1 mm either side of those decide. */
static void test_shaft_range(void **state)
{
    RobotParameter P;
    double near_, far_;
    (void)state;
    robot_param_default(&P);
    near_ = fabs(P.WorkspaceYMax + P.Middle2 - P.Middleheight);
    far_ = hypot(P.WorkspaceRadius, P.WorkspaceYMin + P.Middle2 - P.Middleheight);

    P.Middle12 = far_ - P.Middle11 - 1e-3; /* lower part too short to reach */
    expect_reject(&P, "geometry.Middle12", "cannot extend");
    P.Middle12 = far_ - P.Middle11 + 1e-3;
    P.Middle12center = 0.4 * P.Middle12;
    expect_accept(&P);

    robot_param_default(&P);
    P.Middle11 = near_ + 1e-3; /* upper part longer than the shortest distance */
    expect_reject(&P, "geometry.Middle11", "cannot shorten");
    P.Middle11 = near_ - 1e-3;
    expect_accept(&P);

    /* Upper joint inside the workspace height range: |D - A| reaches 0 on the axis. */
    robot_param_default(&P);
    P.Middleheight = -0.7;
    expect_reject(&P, "geometry.Middle11", "cannot shorten");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_pass_quickly),
        cmocka_unit_test(test_non_finite),
        cmocka_unit_test(test_masses_positive),
        cmocka_unit_test(test_lengths_positive),
        cmocka_unit_test(test_inertias_nonnegative),
        cmocka_unit_test(test_ratios_speeds_torques),
        cmocka_unit_test(test_theta_order),
        cmocka_unit_test(test_friction_breakpoints),
        cmocka_unit_test(test_workspace_bounds),
        cmocka_unit_test(test_mass_centres_on_their_bodies),
        cmocka_unit_test(test_home_unreachable),
        cmocka_unit_test(test_workspace_unreachable),
        cmocka_unit_test(test_workspace_outside_limits),
        cmocka_unit_test(test_limit_between_samples),
        cmocka_unit_test(test_workspace_singular),
        cmocka_unit_test(test_shaft_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
