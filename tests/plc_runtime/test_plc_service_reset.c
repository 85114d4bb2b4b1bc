/* test_plc_service_reset.c -- service mode with an I/O driver on the emulated timeline, robot
 * free: the driver sees service mode from the bus instant of the violation's detection on, the
 * bus runs on while no class does, plc_client_service_reset (from the non-cyclic world between
 * bus cycles) restarts class #1 on its grid with the cycles numbered on, no violation for the
 * cycles not run, the hooks armed again; the refusals; without a driver the timeline still ends. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "plc_runtime/plc_client.h"
#include "plc_runtime/plc_emulate.h"
#include "plc_runtime/plc_iodriver.h"
#include "plc_runtime/plc_runtime.h"
#include "tests/plc_runtime/plc_test.h"

#define T 400000LL /* ns: class #1 = the bus cycle */
#define N 200      /* bus instants recorded */

static struct {
    int h_out;
    int service[N];       /* plc_io_service_mode per bus instant (index t / T) */
    uint64_t ran[N];      /* class-#1 cycle numbers, in the order they ran */
    int nran;
    int hooks;
    int reset_at;         /* bus instant of the reset, 0: none */
    int reset_rc, reset_again_rc;
} W;

static int drv_init(PlcIoSetup *io, const char *const *options, void *user)
{
    (void)options;
    (void)user;
    W.h_out = plc_io_declare_output(io, "w.out", &plc_type_lreal, "");
    return W.h_out >= 0 ? 0 : -1;
}

static void drv_cycle(PlcIoBus *bus, int64_t t_ns, void *user)
{
    (void)user;
    if (t_ns / T < N)
        W.service[t_ns / T] = plc_io_service_mode(bus);
}

static void hook(void *user)
{
    (void)user;
    W.hooks++;
}

static int prog_init(PlcContext *ctx, void *user)
{
    (void)user;
    return plc_register_safe_stop(ctx, hook, NULL);
}

static void prog_cyclic(PlcContext *ctx, void *user)
{
    (void)user;
    if (W.nran < N)
        W.ran[W.nran++] = plc_cycle_count(ctx);
}

static void between(PlcRuntime *rt, int64_t t, void *user)
{
    (void)user;
    if (W.reset_at && t == W.reset_at * T) {
        W.reset_rc = plc_client_service_reset(rt);
        W.reset_again_rc = plc_client_service_reset(rt);
    }
}

static PlcRuntime *start(PlcConfig *cfg, int with_io)
{
    static const PlcProgram prog = {"Count", prog_init, prog_cyclic, NULL, NULL};
    static const PlcIoDriver drv = {"watch", drv_init, drv_cycle, NULL, NULL};
    char table[512];
    snprintf(table, sizeof table,
             "[system]\nreaction = service\ncost_model = fixed\ncost = 10 us\n"
             "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\nprograms = Count\n"
             "[fault]\nprogram = Count\nextra = 900 us\ncycles = 10\n%s",
             with_io ? "[io]\ndriver = watch\n" : "");
    memset(&W, 0, sizeof W);
    plc_registry_clear();
    plc_io_registry_clear();
    assert_int_equal(plc_register_program(&prog), PLC_OK);
    assert_int_equal(plc_io_register_driver(&drv), PLC_OK);
    return plc_test_start(cfg, table, 1, 0);
}

static void finish(PlcRuntime *rt)
{
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
    plc_registry_clear();
    plc_io_registry_clear();
}

static void test_reset_restarts_on_the_grid(void **state)
{
    (void)state;
    PlcConfig cfg;
    PlcRuntime *rt = start(&cfg, 1);
    W.reset_at = 50;
    plc_runtime_set_between(rt, between, NULL);
    assert_int_equal(plc_client_service_reset(rt), PLC_ERR_STATE); /* not in service mode */
    PlcRunLimits lim = {0, 100 * T, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), 0);
    /* Cycle 10 (released at 9 T) runs 910 us: its deadline 9 T + 0.8 ms = 11 T is the
     * violation; the bus instant 11 T already sees service mode (detected before it). */
    for (int k = 0; k <= 10; k++)
        assert_int_equal(W.service[k], 0);
    for (int k = 11; k < 50; k++)
        assert_int_equal(W.service[k], 1);        /* the bus ran on, the driver saw it */
    for (int k = 50; k < 100; k++)
        assert_int_equal(W.service[k], 0);        /* reset at 50 T: before that bus cycle */
    assert_int_equal(W.reset_rc, PLC_OK);
    assert_int_equal(W.reset_again_rc, PLC_ERR_STATE);
    /* Class #1: cycles 1..10 ran, then from 51 (released at 50 T) to 100 (at 99 T): the cycle
     * numbers stay the places on the grid, 11..50 were not run. */
    assert_int_equal(W.nran, 10 + 50);
    for (int i = 0; i < 10; i++)
        assert_int_equal(W.ran[i], (uint64_t)i + 1);
    for (int i = 10; i < W.nran; i++)
        assert_int_equal(W.ran[i], (uint64_t)i + 41);
    assert_int_equal(plc_client_violations(rt), 1);  /* the cycles not run are no violations */
    assert_int_equal(plc_client_service_mode(rt), 0);
    assert_int_equal(W.hooks, 1);
    finish(rt);
}

/* Without a reset the bus runs to the end of the run; the hooks are armed again after one. */
static void test_bus_runs_on_until_the_end(void **state)
{
    (void)state;
    PlcConfig cfg;
    PlcRuntime *rt = start(&cfg, 1);
    PlcRunLimits lim = {0, 60 * T, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), 0);
    assert_int_equal(W.nran, 10);
    for (int k = 11; k < 60; k++)
        assert_int_equal(W.service[k], 1);
    assert_int_equal(plc_client_service_mode(rt), 1);
    assert_true(rt->elapsed_ns == 60 * T);
    finish(rt);
}

/* No driver: the timeline ends at service mode, as before (nothing outside to keep alive). */
static void test_no_driver_timeline_ends(void **state)
{
    (void)state;
    PlcConfig cfg;
    PlcRuntime *rt = start(&cfg, 0);
    PlcRunLimits lim = {0, 100 * T, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), 0);
    assert_int_equal(W.nran, 10);
    assert_true(rt->elapsed_ns == 11 * T);
    assert_int_equal(plc_client_service_mode(rt), 1);
    finish(rt);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reset_restarts_on_the_grid),
        cmocka_unit_test(test_bus_runs_on_until_the_end),
        cmocka_unit_test(test_no_driver_timeline_ends),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
