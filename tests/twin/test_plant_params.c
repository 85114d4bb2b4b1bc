/* test_plant_params.c -- the plant's "true robot" file: the shipped plant.params is
 * MODEL.md's robot with the default motors and solver, the examples load with the mismatch
 * or the solver they describe, and bad files are refused with file, line, section and key, all or nothing.
 * Run from the repository root (as tests/run_tests.sh does). */
#include <stdio.h>
#include <unistd.h>
#include "tests/dynamics/tolerance.h"
#include "twin/robot_plant.h"

static void test_shipped_file_is_the_default(void **state)
{
    PlantParams def, got;
    ParseError err;
    (void)state;
    plant_params_default(&def);
    memset(&got, 0, sizeof got);
    got = def;
    got.robot.MassLoad = 99.0; /* must be overwritten by the file */
    got.torque_constant[2] = 5.0;
    if (plant_params_load("twin/plant.params", &got, &err) != 0)
        fail_msg("plant.params: line %d: %s", err.line, err.reason);
    assert_memory_equal(&got, &def, sizeof def);
}

static void test_examples(void **state)
{
    PlantParams pp;
    ParseError err;
    int i;
    (void)state;
    plant_params_default(&pp);
    assert_int_equal(plant_params_load("twin/examples/plant-kt3.params", &pp, &err), 0);
    for (i = 0; i < 4; i++) /* thesis 10.1: three times the motor data */
        assert_close(pp.torque_constant[i], 3.0 * PLANT_DEFAULT_TORQUE_CONSTANT, 1e-15);
    plant_params_default(&pp);
    assert_int_equal(plant_params_load("twin/examples/plant-payload.params", &pp, &err), 0);
    assert_true(pp.robot.MassLoad == 0.35); /* MODEL.md's 0.35 kg load */
    assert_true(pp.robot.GearInertia > 0.0);
    /* the solver files: CVODE at the reference tolerance / at the former twin's */
    plant_params_default(&pp);
    assert_int_equal(pp.integrator, PLANT_ERK);
    assert_int_equal(plant_params_load("twin/examples/plant-reference.params", &pp,
                                       &err), 0);
    assert_int_equal(pp.integrator, PLANT_CVODE);
    assert_true(pp.rtol == PLANT_REFERENCE_RTOL);
    assert_true(pp.robot.MassLoad == 0.1); /* only [solver]: the robot is MODEL.md's */
    plant_params_default(&pp);
    assert_int_equal(plant_params_load("twin/examples/plant-cvode.params", &pp, &err),
                     0);
    assert_int_equal(pp.integrator, PLANT_CVODE);
    assert_true(pp.rtol == PLANT_CVODE_RTOL);
}

static const char *write_tmp(const char *text)
{
    static char path[64];
    FILE *f;
    snprintf(path, sizeof path, "/tmp/test_plant_params.%ld", (long)getpid());
    f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

/* Each bad file: the error names the line, section and key, and *pp stays as it was. */
static void expect_error(const char *text, ParseErrorCode code, int line, const char *section,
                         const char *key)
{
    PlantParams pp, before;
    ParseError err;
    const char *path = write_tmp(text);
    plant_params_default(&pp);
    before = pp;
    assert_int_equal(plant_params_load(path, &pp, &err), -1);
    remove(path);
    assert_int_equal(err.code, code);
    assert_int_equal(err.line, line);
    assert_string_equal(err.section, section);
    assert_string_equal(err.key, key);
    assert_memory_equal(&pp, &before, sizeof pp);
}

static void test_errors(void **state)
{
    (void)state;
    expect_error("[masses]\nMassLoad = 0.2\n[motors]\nTorqueConstant5 = 1\n", PARSE_ERR_UNKNOWN,
                 4, "motors", "TorqueConstant5");
    expect_error("[motors]\nBrakeTorque1 = 2\nBrakeTorque1 = 3\n", PARSE_ERR_DUPLICATE, 3,
                 "motors", "BrakeTorque1");
    expect_error("[motors]\nTorqueConstant2 = 0.8x\n", PARSE_ERR_VALUE, 2, "motors",
                 "TorqueConstant2");
    expect_error("[motors]\n\nTorqueConstant3 = 0\n", PARSE_ERR_VALUE, 3, "motors",
                 "TorqueConstant3");
    expect_error("[motors]\nBrakeTorque4 = -1\n", PARSE_ERR_VALUE, 2, "motors", "BrakeTorque4");
    /* the robot part: params/ reads and validates it (a motor change before it is dropped) */
    expect_error("[motors]\nTorqueConstant1 = 2.4\n[geometry]\nl3 = -0.8\n", PARSE_ERR_VALUE, 4,
                 "geometry", "l3");
    expect_error("[motor]\nTorqueConstant1 = 2.4\n", PARSE_ERR_UNKNOWN, 1, "motor", "");
    /* [solver]: a known integrator, rtol a number in [1e-13, 1e-6], each key once */
    expect_error("[solver]\nintegrator = rk4\n", PARSE_ERR_VALUE, 2, "solver", "integrator");
    expect_error("[solver]\nintegrator = cvode\n\nrtol = 1e-3\n", PARSE_ERR_VALUE, 4, "solver",
                 "rtol");
    expect_error("[solver]\nrtol = 1e-14\n", PARSE_ERR_VALUE, 2, "solver", "rtol");
    expect_error("[solver]\nrtol = tight\n", PARSE_ERR_VALUE, 2, "solver", "rtol");
    expect_error("[solver]\nintegrator = erk\nintegrator = cvode\n", PARSE_ERR_DUPLICATE, 3,
                 "solver", "integrator");
    expect_error("[solver]\nmethod = erk\n", PARSE_ERR_UNKNOWN, 2, "solver", "method");
}

static void test_validate(void **state)
{
    PlantParams pp;
    ParseError err;
    (void)state;
    plant_params_default(&pp);
    assert_int_equal(plant_params_validate(&pp, &err), 0);
    pp.torque_constant[1] = NAN;
    assert_int_equal(plant_params_validate(&pp, &err), -1);
    assert_string_equal(err.key, "TorqueConstant2");
    plant_params_default(&pp);
    pp.brake_torque[0] = 1e9;
    assert_int_equal(plant_params_validate(&pp, &err), -1);
    assert_string_equal(err.key, "BrakeTorque1");
    plant_params_default(&pp);
    pp.integrator = (PlantIntegrator)7;
    assert_int_equal(plant_params_validate(&pp, &err), -1);
    assert_string_equal(err.key, "integrator");
    plant_params_default(&pp);
    pp.rtol = NAN;
    assert_int_equal(plant_params_validate(&pp, &err), -1);
    assert_string_equal(err.key, "rtol");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shipped_file_is_the_default),
        cmocka_unit_test(test_examples),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_validate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
