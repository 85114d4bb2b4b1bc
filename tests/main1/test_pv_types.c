/* test_pv_types.c -- the process-variable descriptors of the application and the twin: every
 * STRUCT type describes its whole C struct (no member left out: a hole or a tail larger than
 * alignment padding fails), and the drive frame's two descriptors (the axis layer's and the
 * twin's, one each side of the bus) are the same member by member. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "plc_runtime/plc_types.h"
#include "twin/twin.h"
#include "tasks/app_params.h"
#include "tasks/axis_interface.h"
#include "tasks/main/error_interface.h"
#include "tasks/main/main1_interface.h"
#include "tasks/model_interface.h"
#include "tasks/motion/mc_drive_types.h"

/* Bytes of t's C struct no member covers, beyond the padding alignment needs: each member
 * starts at the first offset its alignment allows after the one before (members in
 * declaration order), and the struct ends at the first multiple of its alignment after the
 * last. A member missing from the table leaves its bytes uncovered. */
static size_t uncovered(const PlcType *t)
{
    size_t end = 0, align = 1, missing = 0;
    for (uint32_t i = 0; i < t->nmembers; i++) {
        const PlcMember *m = &t->members[i];
        size_t a = plc_type_align(m->type), start = (end + a - 1) / a * a;
        assert_true(m->offset >= end);   /* declaration order, no overlap */
        missing += m->offset - start;
        end = m->offset + plc_type_size(m->type);
        if (a > align)
            align = a;
    }
    size_t size = (end + align - 1) / align * align;
    assert_true(t->size >= size);
    return missing + (t->size - size);
}

static void test_structs_are_described_whole(void **state)
{
    (void)state;
    const PlcType *types[] = {&app_param_request_type, &app_param_verdict_type,
                              &axis_request_type, &axis_state_type, &axis_config_type,
                              &model_type_param_set, &model_type_setpoint,
                              &model_type_jacobian_output, &model_type_initial_request,
                              &model_type_initial_output, &model_type_output, &error_list_type,
                              &error_status_type, &main_command_type, &main_reply_type,
                              &main_status_type, &mc_drive_command_type, &mc_drive_status_type,
                              &twin_type_drive_command, &twin_type_drive_status};
    for (size_t k = 0; k < sizeof types / sizeof types[0]; k++) {
        size_t gap = uncovered(types[k]);
        if (gap)
            fail_msg("STRUCT %s: %zu bytes of its C struct not described", types[k]->name, gap);
    }
}

static void expect_same(const PlcType *a, const PlcType *b)
{
    assert_int_equal(a->size, b->size);
    assert_int_equal(a->nmembers, b->nmembers);
    for (uint32_t i = 0; i < a->nmembers; i++) {
        assert_string_equal(a->members[i].name, b->members[i].name);
        assert_int_equal(a->members[i].offset, b->members[i].offset);
        assert_ptr_equal(a->members[i].type, b->members[i].type);
        assert_string_equal(a->members[i].unit, b->members[i].unit);
    }
}

static void test_both_sides_of_the_bus_agree(void **state)
{
    (void)state;
    expect_same(&mc_drive_command_type, &twin_type_drive_command);
    expect_same(&mc_drive_status_type, &twin_type_drive_status);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_structs_are_described_whole),
        cmocka_unit_test(test_both_sides_of_the_bus_agree),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
