/* test_plc_types.c -- type descriptors: sizes and alignment from the IEC 61131-3 elementary
 * types (IEC 61131-3 table 10: SINT 8 bit ... LREAL 64 bit), printable names, the refusals of a
 * malformed descriptor, structural equality, layout signatures and member paths. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "plc_runtime/plc_types.h"

typedef struct Pose { double x, y, z; int32_t mode; } Pose;   /* 8+8+8+4 (+4 padding) */
static const PlcMember POSE_MEMBERS[] = {
    PLC_MEMBER(Pose, x, &plc_type_lreal, "m"),
    PLC_MEMBER(Pose, y, &plc_type_lreal, "m"),
    PLC_MEMBER(Pose, z, &plc_type_lreal, "m"),
    PLC_MEMBER(Pose, mode, &plc_type_dint, ""),
};
static const PlcType POSE = PLC_STRUCT_TYPE(Pose, POSE_MEMBERS, 4);
static const PlcType JOINTS = PLC_ARRAY_TYPE(&plc_type_lreal, 4);
static const PlcType MSG = PLC_STRING_TYPE(80);
static const PlcEnumValue STATE_VALUES[] = {{"Idle", 0}, {"Homing", 1}, {"Moving", 2}, {"Error", 9}};
static const PlcType STATE = PLC_ENUM_TYPE("MainState", STATE_VALUES, 4);

static void test_elementary_sizes(void **state)
{
    (void)state;
    const PlcType *t[] = {&plc_type_bool, &plc_type_sint, &plc_type_int, &plc_type_dint,
                          &plc_type_lint, &plc_type_usint, &plc_type_uint, &plc_type_udint,
                          &plc_type_ulint, &plc_type_real, &plc_type_lreal};
    const size_t bits[] = {8, 8, 16, 32, 64, 8, 16, 32, 64, 32, 64}; /* BOOL stored in a byte */
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        assert_int_equal(plc_type_size(t[i]) * 8, bits[i]);
        assert_int_equal(plc_type_align(t[i]), bits[i] / 8);
        assert_int_equal(plc_type_check(t[i], NULL, 0), 0);
    }
    assert_int_equal(plc_type_size(&STATE), 4);   /* an enumeration is stored as a DINT */
    assert_int_equal(plc_type_size(&MSG), 81);    /* 80 characters and the terminator */
    assert_int_equal(plc_type_size(&JOINTS), 32);
    assert_int_equal(plc_type_size(&POSE), sizeof(Pose));
    assert_int_equal(plc_type_align(&POSE), 8);
}

static void test_printable_names(void **state)
{
    (void)state;
    char buf[PLC_TYPE_NAME_MAX];
    static const PlcType GRID = PLC_ARRAY_TYPE(&JOINTS, 3);
    static const PlcType OFFSET = {PLC_T_ARRAY, NULL, 0, 3, 1, &plc_type_int, NULL, 0, NULL, 0};
    assert_string_equal(plc_type_name(&plc_type_lreal, buf, sizeof buf), "LREAL");
    assert_string_equal(plc_type_name(&plc_type_udint, buf, sizeof buf), "UDINT");
    assert_string_equal(plc_type_name(&JOINTS, buf, sizeof buf), "ARRAY[0..3] OF LREAL");
    assert_string_equal(plc_type_name(&GRID, buf, sizeof buf),
                        "ARRAY[0..2] OF ARRAY[0..3] OF LREAL");
    assert_string_equal(plc_type_name(&OFFSET, buf, sizeof buf), "ARRAY[1..3] OF INT");
    assert_string_equal(plc_type_name(&MSG, buf, sizeof buf), "STRING[80]");
    assert_string_equal(plc_type_name(&POSE, buf, sizeof buf), "Pose");
    assert_string_equal(plc_type_name(&STATE, buf, sizeof buf), "MainState");
    assert_string_equal(plc_enum_name(&STATE, 9), "Error");
    assert_null(plc_enum_name(&STATE, 3));
}

typedef struct Bad { double a; int32_t b; } Bad;
static void expect_refused(const PlcType *t, const char *why_part)
{
    char why[128];
    assert_int_equal(plc_type_check(t, why, sizeof why), -1);
    if (!strstr(why, why_part))
        fail_msg("reason '%s' does not say '%s'", why, why_part);
}

static void test_malformed_descriptors_refused(void **state)
{
    (void)state;
    static const PlcMember MISALIGNED[] = {{"a", 4, &plc_type_lreal, ""}};
    static const PlcMember OUTSIDE[] = {{"a", 0, &plc_type_lreal, ""}, {"b", 16, &plc_type_dint, ""}};
    static const PlcMember TWICE[] = {{"a", 0, &plc_type_lreal, ""}, {"a", 8, &plc_type_dint, ""}};
    static const PlcMember NO_TYPE[] = {{"a", 0, NULL, ""}};
    static const PlcEnumValue SAME[] = {{"On", 1}, {"Off", 1}};
    static const PlcType t1 = PLC_STRUCT_TYPE(Bad, MISALIGNED, 1);
    static const PlcType t2 = PLC_STRUCT_TYPE(Bad, OUTSIDE, 2);
    static const PlcType t3 = PLC_STRUCT_TYPE(Bad, TWICE, 2);
    static const PlcType t4 = PLC_STRUCT_TYPE(Bad, NO_TYPE, 1);
    static const PlcType t5 = PLC_ENUM_TYPE("Switch", SAME, 2);
    static const PlcType t6 = PLC_STRING_TYPE(0);
    static const PlcType t7 = PLC_ARRAY_TYPE(NULL, 3);
    static const PlcType t8 = {(PlcTypeKind)99, NULL, 0, 0, 0, NULL, NULL, 0, NULL, 0};
    expect_refused(&t1, "misaligned");
    expect_refused(&t2, "outside");
    expect_refused(&t3, "twice");
    expect_refused(&t4, "no type descriptor");
    expect_refused(&t5, "repeats");
    expect_refused(&t6, "STRING length");
    expect_refused(&t7, "no type descriptor");
    expect_refused(&t8, "unknown type kind");
    assert_int_equal(plc_type_size(&t8), 0);
}

static void test_structural_equality_and_signature(void **state)
{
    (void)state;
    /* A client that builds its own copy of the descriptor matches the program's. */
    static const PlcMember COPY[] = {
        {"x", offsetof(Pose, x), &plc_type_lreal, "m"}, {"y", offsetof(Pose, y), &plc_type_lreal, "m"},
        {"z", offsetof(Pose, z), &plc_type_lreal, "m"}, {"mode", offsetof(Pose, mode), &plc_type_dint, ""}};
    static const PlcMember IN_MM[] = {
        {"x", offsetof(Pose, x), &plc_type_lreal, "mm"}, {"y", offsetof(Pose, y), &plc_type_lreal, "m"},
        {"z", offsetof(Pose, z), &plc_type_lreal, "m"}, {"mode", offsetof(Pose, mode), &plc_type_dint, ""}};
    static const PlcType POSE2 = PLC_STRUCT_TYPE(Pose, COPY, 4);
    static const PlcType POSE_MM = PLC_STRUCT_TYPE(Pose, IN_MM, 4);
    static const PlcType J5 = PLC_ARRAY_TYPE(&plc_type_lreal, 5);
    static const PlcType JR = PLC_ARRAY_TYPE(&plc_type_real, 4);
    assert_true(plc_type_equal(&POSE, &POSE2));
    assert_true(plc_type_signature(&POSE) == plc_type_signature(&POSE2));
    assert_false(plc_type_equal(&POSE, &POSE_MM));   /* a unit is part of the layout */
    assert_true(plc_type_signature(&POSE) != plc_type_signature(&POSE_MM));
    assert_false(plc_type_equal(&JOINTS, &J5));
    assert_false(plc_type_equal(&JOINTS, &JR));
    assert_false(plc_type_equal(&plc_type_lreal, &plc_type_lint));
    assert_true(plc_type_signature(&JOINTS) != plc_type_signature(&J5));
}

static void test_member_paths(void **state)
{
    (void)state;
    typedef struct Axes { Pose tcp; double q[4]; } Axes;
    static const PlcType Q = PLC_ARRAY_TYPE(&plc_type_lreal, 4);
    static const PlcMember M[] = {PLC_MEMBER(Axes, tcp, &POSE, ""), PLC_MEMBER(Axes, q, &Q, "rad")};
    static const PlcType AXES = PLC_STRUCT_TYPE(Axes, M, 2);
    size_t off;
    const PlcType *sub;
    assert_int_equal(plc_type_locate(&AXES, "tcp.z", &off, &sub), 0);
    assert_int_equal(off, offsetof(Axes, tcp) + offsetof(Pose, z));
    assert_ptr_equal(sub, &plc_type_lreal);
    assert_int_equal(plc_type_locate(&AXES, "q[2]", &off, &sub), 0);
    assert_int_equal(off, offsetof(Axes, q) + 2 * sizeof(double));
    assert_int_equal(plc_type_locate(&AXES, "", &off, &sub), 0);
    assert_ptr_equal(sub, &AXES);
    assert_int_equal(plc_type_locate(&AXES, "q[4]", &off, &sub), -1);   /* past the upper bound */
    assert_int_equal(plc_type_locate(&AXES, "tcp.w", &off, &sub), -1);
    assert_int_equal(plc_type_locate(&AXES, "q.x", &off, &sub), -1);
    assert_int_equal(plc_type_locate(&AXES, "tcp[0]", &off, &sub), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_elementary_sizes),
        cmocka_unit_test(test_printable_names),
        cmocka_unit_test(test_malformed_descriptors_refused),
        cmocka_unit_test(test_structural_equality_and_signature),
        cmocka_unit_test(test_member_paths),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
