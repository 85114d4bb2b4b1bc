/* test_plc_api.c -- the public PLC API as an application program sees it: the program part
 * below includes nothing but plc_api.h (as tasks/ must), then the harness checks the API's
 * explicit error returns. */
#include "plc_runtime/plc_api.h"

/* ---- application side: only plc_api.h ---- */
static int pv_set, pv_ref, late_declare_rc, late_stop_rc, write_rc, read_rc;
static double seen_ref;
static void stop_axes(void *user) { (void)user; }
static int axis_init(PlcContext *ctx, void *user)
{
    (void)user;
    pv_set = plc_pv_declare(ctx, "axis0.s_set", 0.0);
    pv_ref = plc_pv_declare(ctx, "main.s_ref", 0.25);
    if (plc_pv_declare(ctx, "axis0.s_set", 1.0) != PLC_ERR_DUPLICATE)
        return -1;
    if (plc_pv_declare(ctx, "", 1.0) != PLC_ERR_ARG)
        return -1;
    return pv_set >= 0 && pv_ref >= 0 ? plc_register_safe_stop(ctx, stop_axes, 0) : -1;
}
static void axis_cyclic(PlcContext *ctx, void *user)
{
    (void)user;
    read_rc = plc_pv_read(ctx, pv_ref, &seen_ref);
    write_rc = plc_pv_write(ctx, pv_set, seen_ref * 2.0);
    late_declare_rc = plc_pv_declare(ctx, "too.late", 0.0);
    late_stop_rc = plc_register_safe_stop(ctx, stop_axes, 0);
    plc_report_instructions(ctx, 1200);
}
static const PlcProgram AXIS_00 = {"Axis_00", axis_init, axis_cyclic, 0, 0};

/* ---- harness ---- */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "plc_runtime/plc_emulate.h"
#include "plc_runtime/plc_runtime.h"
#include "tests/plc_runtime/plc_test.h"

static void test_program_against_the_api(void **state)
{
    (void)state;
    PlcConfig cfg;
    plc_registry_clear();
    assert_int_equal(plc_register_program(&AXIS_00), PLC_OK);
    assert_int_equal(plc_register_program(&AXIS_00), PLC_ERR_DUPLICATE);
    PlcProgram bad = {"bad name", 0, 0, 0, 0};
    assert_int_equal(plc_register_program(&bad), PLC_ERR_ARG);
    assert_int_equal(plc_register_program(NULL), PLC_ERR_ARG);
    PlcRuntime *rt = plc_test_start(&cfg, "[system]\ncost_model = reported\n"
                                         "ns_per_instruction = 1.5\n"
                                         "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
                                         "programs = Axis_00\n", 1, 0);
    assert_int_equal(rt->nsafe_stop, 1);
    PlcRunLimits lim = {4, 0, NULL};
    plc_emulate_run(rt, &lim, NULL);
    assert_int_equal(read_rc, PLC_OK);
    assert_true(seen_ref == 0.25);
    assert_int_equal(write_rc, PLC_OK);
    assert_int_equal(late_declare_rc, PLC_ERR_STATE);
    assert_int_equal(late_stop_rc, PLC_ERR_STATE);
    double v = 0;
    assert_int_equal(plc_client_read_lreal(rt, pv_set, &v), PLC_OK);
    assert_true(v == 0.5);
    assert_int_equal(plc_client_write_lreal(rt, pv_set, 1.0), PLC_ERR_OWNER);
    v = 7.0;
    assert_int_equal(plc_pv_read(&rt->ctx[0], 9999, &v), PLC_ERR_HANDLE);
    assert_true(v == 7.0); /* a refused read leaves *out alone */
    assert_int_equal(plc_pv_write(&rt->ctx[0], -1, 0.0), PLC_ERR_HANDLE);
    assert_int_equal(plc_pv_find(&rt->ctx[0], "nope"), PLC_ERR_NOT_FOUND);
    /* 1200 instructions x 1.5 ns = 1.8 us per cycle on the target. */
    assert_int_equal(rt->prog[0].net.max_ns, 1800);
    assert_int_equal(rt->prof[0].busy_ns, 4 * 1800);
    /* The rest of the explicit error returns. */
    assert_int_equal(plc_pv_declare(NULL, "x", 0.0), PLC_ERR_ARG);
    assert_int_equal(plc_pv_declare(&rt->ctx[0], "after.start", 0.0), PLC_ERR_STATE);
    assert_int_equal(plc_pv_find(NULL, "x"), PLC_ERR_ARG);
    assert_int_equal(plc_pv_find(&rt->ctx[0], NULL), PLC_ERR_ARG);
    assert_int_equal(plc_pv_write(NULL, pv_set, 0.0), PLC_ERR_ARG);
    assert_int_equal(plc_pv_read(NULL, pv_set, &v), PLC_ERR_ARG);
    assert_int_equal(plc_pv_read(&rt->ctx[0], pv_set, NULL), PLC_ERR_ARG);
    assert_int_equal(plc_register_safe_stop(NULL, stop_axes, 0), PLC_ERR_ARG);
    assert_int_equal(plc_register_safe_stop(&rt->ctx[0], NULL, 0), PLC_ERR_ARG);
    assert_int_equal(plc_client_write_lreal(rt, 999, 0.0), PLC_ERR_HANDLE);
    assert_int_equal(plc_client_read_lreal(rt, -1, &v), PLC_ERR_HANDLE);
    assert_int_equal(plc_task_class(NULL), PLC_ERR_ARG);
    assert_int_equal(plc_cycle_start_ns(NULL), 0);
    assert_int_equal(plc_cycle_time_ns(NULL), 0);
    assert_int_equal(plc_cycle_count(NULL), 0);
    assert_int_equal(plc_is_emulated(NULL), 0);
    plc_report_cost_ns(NULL, 5);        /* ignored, no crash */
    plc_report_instructions(NULL, 5);
    plc_log(NULL, PLC_LOG_INFO, "ignored");
    /* The time base as a program sees it: class #1 of 0.4 ms, its fourth (last) cycle
     * released at 3 x 0.4 ms on the virtual clock. */
    assert_int_equal(plc_task_class(&rt->ctx[0]), 1);
    assert_int_equal(plc_cycle_time_ns(&rt->ctx[0]), 400000);
    assert_int_equal(plc_cycle_count(&rt->ctx[0]), 4);
    assert_int_equal(plc_cycle_start_ns(&rt->ctx[0]), 3 * 400000);
    assert_int_equal(plc_is_emulated(&rt->ctx[0]), 1);
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

/* Fixed tables refuse the entry past their size with PLC_ERR_FULL: safe-stop hooks (init),
 * process-variable names too long for the table (PLC_ERR_ARG), and the program registry. */
static int full_rc, long_name_rc;
static int hooks_init(PlcContext *ctx, void *user)
{
    (void)user;
    for (int i = 0; i < PLC_MAX_SAFE_STOP; i++)
        if (plc_register_safe_stop(ctx, stop_axes, 0) != PLC_OK)
            return -1;
    full_rc = plc_register_safe_stop(ctx, stop_axes, 0);
    char name[PLC_PV_NAME_MAX + 1];
    memset(name, 'v', PLC_PV_NAME_MAX);
    name[PLC_PV_NAME_MAX] = '\0';
    long_name_rc = plc_pv_declare(ctx, name, 0.0);
    return 0;
}

static void test_full_tables(void **state)
{
    (void)state;
    PlcConfig cfg;
    plc_registry_clear();
    PlcProgram hooks = {"Hooks", hooks_init, 0, 0, 0};
    assert_int_equal(plc_register_program(&hooks), PLC_OK);
    PlcRuntime *rt = plc_test_start(&cfg, "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
                                         "programs = Hooks\n", 1, 0);
    assert_int_equal(full_rc, PLC_ERR_FULL);
    assert_int_equal(long_name_rc, PLC_ERR_ARG);
    plc_runtime_destroy(rt);
    char name[16];
    int rc = PLC_OK, n = plc_registry_count();
    for (; rc == PLC_OK && n < 1000; n++) {
        snprintf(name, sizeof name, "P%d", n);
        PlcProgram p = {name, 0, 0, 0, 0};
        rc = plc_register_program(&p);
    }
    assert_int_equal(rc, PLC_ERR_FULL);
    /* It holds at least the programs of the largest configuration. */
    assert_true(plc_registry_count() >= PLC_MAX_PROGRAMS);
    plc_registry_clear();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_program_against_the_api),
        cmocka_unit_test(test_full_tables),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
