/* test_pv_types.c -- the process-variable descriptors of the application and of the drive
 * frame: every STRUCT type describes its whole C struct (no member left out: a hole or a tail
 * larger than alignment padding fails). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "drive/drive_frame_types.h"
#include "plc_runtime/plc_types.h"
#include "tasks/app_params.h"
#include "tasks/axis_interface.h"
#include "tasks/main/error_interface.h"
#include "tasks/main/main1_interface.h"
#include "tasks/model_interface.h"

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
                              &main_status_type, &drive_command_type, &drive_status_type};
    for (size_t k = 0; k < sizeof types / sizeof types[0]; k++) {
        size_t gap = uncovered(types[k]);
        if (gap)
            fail_msg("STRUCT %s: %zu bytes of its C struct not described", types[k]->name, gap);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_structs_are_described_whole),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
