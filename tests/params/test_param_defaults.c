/* test_param_defaults.c -- robot_param_default() is MODEL.md's parameter set: every field
 * against MODEL.md's table of defaults, its friction defaults, its limits and workspace
 * (transcribed from the page), and the forearm-pair inertias against thesis eq. 39. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include "robot/robot_param.h"

#define MODEL(field, value) {#field, offsetof(RobotParameter, field), value}

typedef struct ModelDefault {
    const char *name;
    size_t offset;
    double value;
} ModelDefault;

static const ModelDefault model[] = {
    MODEL(RAD, 0.200), MODEL(lmitt, 0.050), MODEL(l4, 0.350), MODEL(l4r, 0.030),
    MODEL(l4center, 0.120), MODEL(l3, 0.800), MODEL(l1, 0.100), MODEL(lspring, 0.050),
    MODEL(MassUpperarm, 0.95), MODEL(Inertial4, 0.0095), MODEL(Masslowerarm, 0.10),
    MODEL(InertiaUnderX, 0.011167), MODEL(InertiaUnderZ, 0.010667), MODEL(MassSpring, 0.02),
    MODEL(MassTravel, 0.50), MODEL(MassLoad, 0.10), MODEL(Iloady, 1.0e-4),
    MODEL(Middleheight, 0.050), MODEL(Middle11, 0.550), MODEL(Middle11center, 0.275),
    MODEL(MassMiddle11, 0.25), MODEL(InertiaMiddle11X, 6.3e-3),
    MODEL(InertiaMiddle11Y, 5.0e-5), MODEL(InertiaMiddle11Z, 6.3e-3), MODEL(Middle12, 0.550),
    MODEL(Middle12center, 0.400), MODEL(MassMiddle12, 0.20), MODEL(InertiaMiddle12X, 4.5e-3),
    MODEL(InertiaMiddle12Y, 4.0e-5), MODEL(InertiaMiddle12Z, 4.5e-3), MODEL(Middle2, 0.030),
    MODEL(MassMiddle2, 0.05), MODEL(Middle3, 0.050), MODEL(GearRatio, 22.0),
    MODEL(GearRatioAxis4, 10.0), MODEL(MotorInertia, 1.9e-4), MODEL(MotorInertiaAxis4, 5.0e-5),
    MODEL(GearInertia, 0.0), MODEL(GearInertiaAxis4, 0.0),
    /* friction: tau_c, omega_1..3 (motor side), tau_sp1..3 */
    MODEL(FrictionCoulomb, 0.170), MODEL(FrictionSpeed1, 200.0), MODEL(FrictionSpeed2, 400.0),
    MODEL(FrictionSpeed3, 628.0), MODEL(FrictionTorque1, 0.155), MODEL(FrictionTorque2, 0.265),
    MODEL(FrictionTorque3, 0.38),
    /* limits and workspace */
    MODEL(ThetaMin, -0.70), MODEL(ThetaMax, 1.60), MODEL(MotorSpeedMax, 628.0),
    MODEL(MotorTorqueMax, 8.0), MODEL(WorkspaceRadius, 0.45), MODEL(WorkspaceYMin, -0.92),
    MODEL(WorkspaceYMax, -0.60),
};

static double field_at(const RobotParameter *P, size_t offset)
{
    return *(const double *)((const char *)P + offset);
}

/* Every field is MODEL.md's number exactly (the same decimal literal, so the same
 * double), and the table above names every field of the struct once. */
static void test_every_field_is_model_md(void **state)
{
    RobotParameter P;
    size_t i;
    (void)state;
    robot_param_default(&P);
    assert_int_equal(sizeof model / sizeof model[0], sizeof(RobotParameter) / sizeof(double));
    for (i = 0; i < sizeof model / sizeof model[0]; i++)
        if (field_at(&P, model[i].offset) != model[i].value)
            fail_msg("%s = %.17g, MODEL.md gives %.17g", model[i].name,
                     field_at(&P, model[i].offset), model[i].value);
}

/* Thesis eq. 39 (MODEL.md, body 3): the forearm pair as two rods of mass m each, m·l3²/12
 * about its own centre, set l1/2 off the pair's axis for X; MODEL.md gives the values
 * rounded to 1e-6 kg m², hence the tolerance. */
static void test_forearm_inertias_follow_eq_39(void **state)
{
    RobotParameter P;
    double rod;
    (void)state;
    robot_param_default(&P);
    rod = P.Masslowerarm * P.l3 * P.l3 / 12.0;
    assert_true(fabs(P.InertiaUnderX - (2.0 * rod + 2.0 * P.Masslowerarm * pow(P.l1 / 2.0, 2)))
                < 1e-6);
    assert_true(fabs(P.InertiaUnderZ - 2.0 * rod) < 1e-6);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_field_is_model_md),
        cmocka_unit_test(test_forearm_inertias_follow_eq_39),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
