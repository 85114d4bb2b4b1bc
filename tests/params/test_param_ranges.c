/* test_param_ranges.c -- the plausible bounds of params/param_ranges.c: the MODEL.md defaults
 * lie inside them, a value just outside any field's bound is refused naming the field (the
 * issue's GearRatio = 1e308 and a 1e308 kg mass among them), and a set at the extremes of
 * the dynamic ranges gives finite torques that still obey the physics. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>
#include "robot/dynamics.h"
#include "params/param_file.h"
#include "params/param_ranges.h"

static void expect_refused(const RobotParameter *P, const char *field)
{
    ParseError err;
    char named[2 * PARSE_ERROR_NAME_MAX + 2];
    memset(&err, 0, sizeof err);
    if (robot_param_validate(P, &err) == 0)
        fail_msg("accepted, expected %s refused", field);
    snprintf(named, sizeof named, "%s.%s", err.section, err.key);
    if (strcmp(named, field) != 0 || err.code != PARSE_ERR_VALUE ||
        !strstr(err.reason, "plausible range"))
        fail_msg("expected %s outside its range, got '%s': %s", field, named, err.reason);
}

static void test_defaults_inside(void **state)
{
    (void)state;
    RobotParameter P;
    robot_param_default(&P);
    for (int i = 0; i < robot_param_field_count; i++) {
        const ParamRange *r = param_range_of(robot_param_fields[i].kind);
        double v = robot_param_get(&P, &robot_param_fields[i]);
        assert_non_null(r);
        if (!(v >= r->min && v <= r->max))
            fail_msg("default %s = %g outside [%g, %g]", robot_param_fields[i].name, v,
                     r->min, r->max);
    }
    ParseError err;
    assert_int_equal(robot_param_validate(&P, &err), 0);
}

/* The issue's findings: both passed the validator, and `delta demo` printed inf. */
static void test_issue_values_refused(void **state)
{
    (void)state;
    RobotParameter P;
    robot_param_default(&P);
    P.GearRatio = 1e308;
    expect_refused(&P, "drives.GearRatio");
    robot_param_default(&P);
    P.MassLoad = 1e308;
    expect_refused(&P, "masses.MassLoad");
}

/* Every field, just above its kind's maximum and just below a positive minimum. */
static void test_every_field_bounded(void **state)
{
    (void)state;
    for (int i = 0; i < robot_param_field_count; i++) {
        const RobotParamField *f = &robot_param_fields[i];
        const ParamRange *r = param_range_of(f->kind);
        char field[64];
        RobotParameter P;
        snprintf(field, sizeof field, "%s.%s", f->section, f->name);
        robot_param_default(&P);
        *robot_param_ref(&P, f) = nextafter(r->max, INFINITY);
        expect_refused(&P, field);
        if (r->min > 0.0 || f->kind == PARAM_OFFSET || f->kind == PARAM_ANGLE) {
            robot_param_default(&P);
            *robot_param_ref(&P, f) = nextafter(r->min, -INFINITY);
            expect_refused(&P, field);
        }
    }
}

/* All eight masses at the 1000 kg bound, every inertia and the gear ratios at theirs: the
 * set validates (none of them enters the geometric checks), and the exact model stays
 * finite at a hard acceleration. At rest the torques are gravity's alone, linear in the
 * masses: 1000 kg everywhere gives 1000 times the torques of 1 kg everywhere (to rounding,
 * a few ulps of the sums: 1e-12 relative). */
static void set_masses(RobotParameter *P, double m)
{
    P->MassUpperarm = P->Masslowerarm = P->MassSpring = P->MassTravel = m;
    P->MassLoad = P->MassMiddle11 = P->MassMiddle12 = P->MassMiddle2 = m;
}

static void test_extremes_stay_finite(void **state)
{
    (void)state;
    const ParamRange *mass = param_range_of(PARAM_MASS), *inertia = param_range_of(PARAM_INERTIA),
                     *ratio = param_range_of(PARAM_RATIO);
    RobotParameter P, P1;
    robot_param_default(&P);
    set_masses(&P, mass->max);
    for (int i = 0; i < robot_param_field_count; i++)
        if (robot_param_fields[i].kind == PARAM_INERTIA)
            *robot_param_ref(&P, &robot_param_fields[i]) = inertia->max;
    P.GearRatio = P.GearRatioAxis4 = ratio->max;
    ParseError err;
    if (robot_param_validate(&P, &err) != 0)
        fail_msg("the extreme set was refused: %s", err.reason);

    const double theta[4] = {0.3, 0.5, 0.7, 0.2}, w[4] = {1.0, -1.0, 0.5, 2.0},
                 a[4] = {500.0, -500.0, 500.0, 500.0}, zero[4] = {0};
    double tau[4];
    assert_int_equal(dyn_inverse_dynamics(&P, theta, w, a, 1, tau), DYN_OK);
    for (int i = 0; i < 4; i++)
        assert_true(isfinite(tau[i]));

    double tau_big[4], tau_one[4];
    P1 = P;
    set_masses(&P1, 1.0);
    assert_int_equal(dyn_inverse_dynamics(&P, theta, zero, zero, 0, tau_big), DYN_OK);
    assert_int_equal(dyn_inverse_dynamics(&P1, theta, zero, zero, 0, tau_one), DYN_OK);
    for (int i = 0; i < 3; i++)
        assert_true(fabs(tau_big[i] - mass->max * tau_one[i]) <= 1e-12 * fabs(tau_big[i]));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_inside),
        cmocka_unit_test(test_issue_values_refused),
        cmocka_unit_test(test_every_field_bounded),
        cmocka_unit_test(test_extremes_stay_finite),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
