#define _GNU_SOURCE
/* test_plc_vars.c -- process variables as programs and clients see them: introspection lists
 * every declared variable with its type, size, unit, owner and flags; a bad handle, a type
 * mismatch, a write from a class that does not produce the variable and a declaration after
 * the start each answer their status; in-place pointers see the hand-over. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "plc_runtime/plc_emulate.h"
#include "tests/plc_runtime/plc_pv_test.h"
#include "tests/plc_runtime/plc_test.h"

static const PlcType Q4 = PLC_ARRAY_TYPE(&plc_type_lreal, 4);
static const PlcType TAU3 = PLC_ARRAY_TYPE(&plc_type_lreal, 3);
static const PlcType MSG = PLC_STRING_TYPE(40);
static const PlcEnumValue STATES[] = {{"Idle", 0}, {"Moving", 1}, {"Error", 2}};
static const PlcType STATE = PLC_ENUM_TYPE("MainState", STATES, 3);

static int pv_q, pv_state, pv_msg, pv_enable, pv_tau;
static int main_init(PlcContext *ctx, void *u)
{
    (void)u;
    static const double q0[4] = {0.1, 0.2, 0.3, 0.4};
    uint8_t on = 1;
    pv_q = plc_pv_declare_typed(ctx, "main.q_set", &Q4, "rad", 0, q0);
    pv_state = plc_pv_declare_typed(ctx, "main.state", &STATE, NULL, 0, NULL);
    pv_msg = plc_pv_declare_typed(ctx, "main.message", &MSG, "", 0, "ready");
    pv_enable = plc_pv_declare_typed(ctx, "main.enable", &plc_type_bool, "", PLC_PV_RETAIN, &on);
    return pv_q >= 0 && pv_state >= 0 && pv_msg >= 0 && pv_enable >= 0 ? 0 : -1;
}
static int dyn_init(PlcContext *ctx, void *u)
{
    (void)u;
    pv_tau = plc_pv_declare_typed(ctx, "dyn.tau_ff", &TAU3, "N m", 0, NULL);
    return pv_tau >= 0 ? 0 : -1;
}

/* Main1 (class #1) writes the joint set values in place; DynModel1 (class #3) reads them. */
static double seen_q[4];
static void main_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    double *q;
    if (plc_pv_edit(ctx, pv_q, &Q4, (void **)&q) == PLC_OK)
        for (int i = 0; i < 4; i++)
            q[i] = (double)plc_cycle_count(ctx) + i;
}
static void dyn_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    plc_pv_get(ctx, pv_q, &Q4, seen_q);
}

static PlcConfig cfg;
static int pv_param;
static PlcRuntime *start_app(void)
{
    char err[PLC_ERR_MAX + 128];
    plc_registry_clear();
    PlcProgram m = {"Main1", main_init, main_cyclic, NULL, NULL};
    PlcProgram d = {"DynModel1", dyn_init, dyn_cyclic, NULL, NULL};
    assert_int_equal(plc_register_program(&m), PLC_OK);
    assert_int_equal(plc_register_program(&d), PLC_OK);
    PlcRuntime *rt = plc_test_create(&cfg, "[system]\ncost_model = fixed\ncost = 10 us\n"
                                          "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
                                          "programs = Main1\n"
                                          "[class 3]\ncycle = 3.2 ms\ntolerance = 3.2 ms\n"
                                          "programs = DynModel1\n", 1, 0);
    RobotParameter p;
    robot_param_default(&p);
    pv_param = plc_client_declare(rt, "hmi.parameter", robot_param_type(), "", PLC_PV_RETAIN, &p);
    assert_true(pv_param >= 0);
    if (plc_runtime_init(rt, err, sizeof err) != 0)
        fail_msg("init: %s", err);
    return rt;
}

static void expect_info(PlcRuntime *rt, int pv, const char *name, const char *type, size_t size,
                        int owner, const char *unit, unsigned flags)
{
    PlcPvInfo in;
    assert_int_equal(plc_client_info(rt, pv, &in), PLC_OK);
    assert_string_equal(in.name, name);
    assert_string_equal(in.type_name, type);
    assert_int_equal(in.size, size);
    assert_int_equal(in.owner_class, owner);
    assert_string_equal(in.unit, unit);
    assert_int_equal(in.flags, flags);
    assert_int_equal(plc_client_find(rt, name), pv);
}

static void test_introspection_lists_every_variable(void **state)
{
    (void)state;
    PlcRuntime *rt = start_app();
    assert_int_equal(plc_client_count(rt), 6);
    assert_int_equal(plc_pv_count(&rt->ctx[0]), 6);
    expect_info(rt, pv_param, "hmi.parameter", "RobotParameter",
                sizeof(double) * (size_t)robot_param_field_count, PLC_OWNER_EXTERNAL, "", PLC_PV_RETAIN);
    expect_info(rt, pv_q, "main.q_set", "ARRAY[0..3] OF LREAL", 32, 1, "rad", 0);
    expect_info(rt, pv_state, "main.state", "MainState", 4, 1, "", 0);
    expect_info(rt, pv_msg, "main.message", "STRING[40]", 41, 1, "", 0);
    expect_info(rt, pv_enable, "main.enable", "BOOL", 1, 1, "", PLC_PV_RETAIN);
    expect_info(rt, pv_tau, "dyn.tau_ff", "ARRAY[0..2] OF LREAL", 24, 3, "N m", 0);
    /* The descriptor itself is listed too: a bridge walks its members. */
    PlcPvInfo in;
    assert_int_equal(plc_pv_info(&rt->ctx[2], pv_param, &in), PLC_OK);
    assert_int_equal(in.type->nmembers, robot_param_field_count);
    assert_string_equal(in.type->members[0].name, robot_param_fields[0].name);
    assert_int_equal(plc_client_info(rt, 6, &in), PLC_ERR_HANDLE);
    /* plc vars prints the same. */
    FILE *f = tmpfile();
    char text[4096];
    plc_runtime_print_vars(rt, f);
    plc_test_read_log(f, text, sizeof text);
    assert_non_null(strstr(text, "dyn.tau_ff"));
    assert_non_null(strstr(text, "ARRAY[0..2] OF LREAL"));
    assert_non_null(strstr(text, "RETAIN"));
    plc_runtime_destroy(rt);
}

static void test_initial_values_and_in_place_handover(void **state)
{
    (void)state;
    PlcRuntime *rt = start_app();
    char msg[41];
    uint8_t on = 0;
    assert_int_equal(plc_client_read(rt, pv_msg, &MSG, msg), PLC_OK);
    assert_string_equal(msg, "ready");
    assert_int_equal(plc_pv_get(&rt->ctx[2], pv_enable, &plc_type_bool, &on), PLC_OK);
    assert_int_equal(on, 1);
    PlcRunLimits lim = {10, 0, NULL};
    plc_emulate_run(rt, &lim, NULL);
    /* Both are released at 3.2 ms; class #1 (cycle 9, 10 us) goes first, so DynModel1's
     * second cycle, starting at 3.21 ms, latches Main1's output of cycle 9. */
    for (int i = 0; i < 4; i++)
        assert_true(seen_q[i] == 9.0 + i);
    PlcPvRef ref;
    double l3 = 0;
    RobotParameter p;
    robot_param_default(&p);
    assert_int_equal(plc_client_ref(rt, "hmi.parameter.l3", &ref), PLC_OK);
    assert_int_equal(plc_client_read_ref(rt, &ref, &l3), PLC_OK);
    assert_true(l3 == p.l3);
    assert_int_equal(plc_client_ref(rt, "main.q_set[3]", &ref), PLC_OK);
    assert_int_equal(plc_client_read_ref(rt, &ref, &l3), PLC_OK);
    assert_true(l3 == 10.0 + 3);       /* Main1's last (tenth) cycle, element 3 */
    assert_int_equal(plc_client_ref(rt, "hmi.parameter.nope", &ref), PLC_ERR_NOT_FOUND);
    assert_int_equal(plc_client_ref(rt, "nothing", &ref), PLC_ERR_NOT_FOUND);
    plc_runtime_destroy(rt);
}

static void test_statuses_of_wrong_access(void **state)
{
    (void)state;
    PlcRuntime *rt = start_app();
    PlcContext *main_ctx = &rt->ctx[0], *dyn = &rt->ctx[2];
    double q[4] = {0}, x = 0;
    void *w;
    const void *r;
    /* a bad handle */
    assert_int_equal(plc_pv_get(main_ctx, 99, &Q4, q), PLC_ERR_HANDLE);
    assert_int_equal(plc_pv_view(main_ctx, -1, &Q4, &r), PLC_ERR_HANDLE);
    assert_null(r);
    assert_int_equal(plc_pv_read(main_ctx, 6, &x), PLC_ERR_HANDLE);
    /* a type mismatch: the LREAL convenience on an array, an array of another length */
    assert_int_equal(plc_pv_read(main_ctx, pv_q, &x), PLC_ERR_TYPE);
    assert_int_equal(plc_pv_get(main_ctx, pv_tau, &Q4, q), PLC_ERR_TYPE);
    assert_int_equal(plc_client_read(rt, pv_q, &TAU3, q), PLC_ERR_TYPE);
    assert_int_equal(plc_pv_get(main_ctx, pv_q, NULL, q), PLC_ERR_ARG);
    /* a write from a class that does not produce it */
    uint64_t before = dyn->owner_errors;
    assert_int_equal(plc_pv_edit(dyn, pv_q, &Q4, &w), PLC_ERR_OWNER);
    assert_null(w);
    assert_int_equal(plc_pv_set(dyn, pv_q, &Q4, q), PLC_ERR_OWNER);
    assert_int_equal(dyn->owner_errors, before + 2);
    assert_int_equal(plc_pv_set(main_ctx, pv_param, robot_param_type(), q), PLC_ERR_OWNER);
    PlcTx tx;
    assert_int_equal(plc_client_begin(rt, &tx), PLC_OK);
    assert_int_equal(plc_client_tx_write(&tx, pv_q, &Q4, q), PLC_ERR_OWNER);  /* a class's */
    assert_int_equal(plc_client_tx_write(&tx, pv_param, &Q4, q), PLC_ERR_TYPE);
    plc_client_abort(&tx);
    /* a declaration after the start */
    assert_int_equal(plc_pv_declare_typed(main_ctx, "late", &Q4, "", 0, NULL), PLC_ERR_STATE);
    assert_int_equal(plc_client_declare(rt, "late", &Q4, "", 0, NULL), PLC_ERR_STATE);
    plc_runtime_destroy(rt);
}

/* Declaration refusals from init: an invalid descriptor (said on the log) and a bad flag. */
static int bad_type_rc, bad_flag_rc;
static int bad_init(PlcContext *ctx, void *u)
{
    (void)u;
    static const PlcType EMPTY = PLC_ARRAY_TYPE(&plc_type_lreal, 0);
    bad_type_rc = plc_pv_declare_typed(ctx, "bad.type", &EMPTY, "", 0, NULL);
    bad_flag_rc = plc_pv_declare_typed(ctx, "bad.flag", &plc_type_lreal, "", 0x100, NULL);
    return 0;
}

static void test_invalid_declarations(void **state)
{
    (void)state;
    plc_registry_clear();
    PlcProgram b = {"Bad", bad_init, NULL, NULL, NULL};
    assert_int_equal(plc_register_program(&b), PLC_OK);
    PlcRuntime *rt = plc_test_create(&cfg, "[class 1]\ncycle = 0.4 ms\ntolerance = 0 ms\n"
                                          "programs = Bad\n", 1, 0);
    FILE *log = tmpfile();
    char err[256], text[2048];
    rt->log_file = log;
    assert_int_equal(plc_runtime_init(rt, err, sizeof err), 0);
    assert_int_equal(bad_type_rc, PLC_ERR_TYPE);
    assert_int_equal(bad_flag_rc, PLC_ERR_ARG);
    assert_int_equal(plc_client_count(rt), 0);
    plc_test_read_log(log, text, sizeof text);
    assert_non_null(strstr(text, "process variable 'bad.type': ARRAY has no elements"));
    rt->log_file = NULL;
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_introspection_lists_every_variable),
        cmocka_unit_test(test_initial_values_and_in_place_handover),
        cmocka_unit_test(test_statuses_of_wrong_access),
        cmocka_unit_test(test_invalid_declarations),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
