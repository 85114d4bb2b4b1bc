/* test_model_interface.c -- the PlcType descriptors of tasks/model_interface.h are valid and
 * match their C structs (sizes, offsets of the members the programs exchange), so every
 * program that declares or views those variables agrees on the layout. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "tasks/model_interface.h"

static void check_struct(const PlcType *t, size_t size)
{
    char why[256] = "";
    int rc = plc_type_check(t, why, sizeof why);
    if (rc != 0)
        fail_msg("%s: %s", t->name, why);
    assert_int_equal(plc_type_size(t), size);
}

static void test_descriptors_valid(void **state)
{
    (void)state;
    check_struct(&model_type_param_set, sizeof(ModelParamSet));
    check_struct(&model_type_setpoint, sizeof(ModelSetpoint));
    check_struct(&model_type_jacobian_output, sizeof(ModelJacobianOutput));
    check_struct(&model_type_initial_request, sizeof(ModelInitialRequest));
    check_struct(&model_type_initial_output, sizeof(ModelInitialOutput));
    check_struct(&model_type_output, sizeof(ModelOutput));
}

/* The parameter array covers the whole RobotParameter: member "P[k]" is field k. */
static void test_param_set_locates_fields(void **state)
{
    (void)state;
    size_t off = 0;
    const PlcType *sub = NULL;
    assert_int_equal(plc_type_locate(&model_type_param_set, "P[3]", &off, &sub), 0);
    assert_int_equal(off, offsetof(ModelParamSet, P) + 3 * sizeof(double));
    assert_int_equal(plc_type_locate(&model_type_setpoint, "ddtheta[2]", &off, &sub), 0);
    assert_int_equal(off, offsetof(ModelSetpoint, ddtheta) + 2 * sizeof(double));
    assert_int_equal(plc_type_locate(&model_type_output, "seq", &off, &sub), 0);
    assert_int_equal(off, offsetof(ModelOutput, seq));
    assert_string_equal(plc_enum_name(&model_type_ff_source, MODEL_FF_EXACT), "exact");
    assert_string_equal(plc_enum_name(&model_type_select, MODEL_SEL_DM2), "dm2");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_descriptors_valid),
        cmocka_unit_test(test_param_set_locates_fields),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
