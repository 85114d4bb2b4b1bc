/* main1_harness.h -- Main1 and ErrorHandling under the runtime, cycle by cycle on the
 * emulated time base, for the tests of tests/main1/: the real axis layer (AxisConfig,
 * Axis_00..Axis_03) in class #1 against four ideal drives (tests/motion/fake_drive.h: one bus
 * cycle of delay each way, the position loop a first-order lag) that the test steps between
 * class-#1 cycles as the bus would; fake model programs in classes #3 and #5 publishing
 * NeWmoving.output and NewDynamic.output (torques the test sets, a divergence it injects);
 * ParamCheck in class #8 with robot_param_validate plugged in; the client variables
 * (Main1.command, Main1.param_request) declared and written as transactions, as the HMI /
 * DDS will. Deterministic. Include after <cmocka.h>. */
#ifndef MAIN1_HARNESS_H
#define MAIN1_HARNESS_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "params/param_file.h"
#include "plc_runtime/plc_app.h"
#include "plc_runtime/plc_emulate.h"
#include "tasks/app_params.h"
#include "tasks/axis_interface.h"
#include "tasks/main/error_interface.h"
#include "tasks/main/main1_interface.h"
#include "tasks/model_interface.h"
#include "tasks/motion/mc_axis.h"
#include "drive/drive_frame_types.h"
#include "tests/motion/fake_drive.h"
#include "plc_runtime/plc_retain.h"
#include "plc_runtime/plc_iodriver.h"
#include "tests/plc_runtime/plc_test.h"

#define H_T 0.0004             /* s: class #1 cycle = bus cycle */
#define H_DRIVE_TAU 0.001      /* s: the ideal drives' closed position loop */

static const char *const h_table =
    "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
    "programs = FakeBus, AxisConfig, Main1, Axis_00, Axis_01, Axis_02, Axis_03, ErrorHandling\n"
    "[class 3]\ncycle = 3.2 ms\ntolerance = 3.2 ms\nprograms = FakeDM1\n"
    "[class 5]\ncycle = 62.4 ms\ntolerance = 62.4 ms\nprograms = FakeDM2\n"
    "[class 8]\ncycle = 500 ms\ntolerance = 500 ms\nprograms = ParamCheck\n";
/* tasks/tasks-class1.cfg's layout: both dynamic models in class #1, after Main1. */
static const char *const h_table_class1 =
    "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
    "programs = FakeBus, AxisConfig, Main1, Axis_00, Axis_01, Axis_02, Axis_03, FakeDM1, "
    "FakeDM2, ErrorHandling\n"
    "[class 8]\ncycle = 500 ms\ntolerance = 500 ms\nprograms = ParamCheck\n";
/* tasks/tasks.cfg's layout with the real model programs (Jacobian1, Initial, NeWmoving,
 * NewDynamic) on the fake drives. */
static const char *const h_table_dm =
    "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
    "programs = FakeBus, AxisConfig, Main1, Axis_00, Axis_01, Axis_02, Axis_03, Jacobian1, "
    "Initial, ErrorHandling\n"
    "[class 3]\ncycle = 3.2 ms\ntolerance = 3.2 ms\nprograms = NeWmoving\n"
    "[class 5]\ncycle = 62.4 ms\ntolerance = 62.4 ms\nprograms = NewDynamic\n"
    "[class 8]\ncycle = 500 ms\ntolerance = 500 ms\nprograms = ParamCheck\n";
/* Without the dynamic models (a layout that has none). */
static const char *const h_table_no_dm =
    "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
    "programs = FakeBus, AxisConfig, Main1, Axis_00, Axis_01, Axis_02, Axis_03, ErrorHandling\n"
    "[class 8]\ncycle = 500 ms\ntolerance = 500 ms\nprograms = ParamCheck\n";

typedef struct Harness {
    PlcConfig cfg;
    PlcRuntime *rt;
    FakeDrive drv[AXIS_COUNT];
    int pv_cmd[AXIS_COUNT], pv_bus[AXIS_COUNT], pv_state[AXIS_COUNT];
    int pv_command, pv_reply, pv_status, pv_prq, pv_param, pv_errors, pv_estatus, pv_initial;
    uint32_t counter, param_counter;
    uint32_t posted;           /* h_post: the counter awaiting its answer, 0: none */
    uint64_t cycle;
    ModelOutput dm_out[2];     /* what the fake models publish */
    double dm_tau_per_seq;     /* N m: nonzero, the fake models' torque encodes their seq */
    ModelOutput *dm_pv[2];
    int c3, c5, c8;            /* class indices of #3, #5, #8 in the table (-1: none) */
    int twin;                  /* the table has [io] driver = twin: the twin is the bus */
} Harness;

static Harness H;
/* The I/O driver registration of a table with [io] (twin_register in test_main1_twin.c,
 * which links the twin), NULL for the fake drives. */
static int (*h_register_io)(void);
/* One more program a test's table names (registered by h_start), or NULL. */
static const PlcProgram *h_extra;
/* Where the runtime's own lines go (the RETAIN restore's), or NULL for none. */
static FILE *h_log;

static inline int h_fakebus_init(PlcContext *ctx, void *user)
{
    (void)user;
    for (int i = 0; i < AXIS_COUNT; i++) {
        H.pv_cmd[i] = plc_pv_declare_typed(ctx, drive_command_pv[i], &drive_command_type, "", 0, NULL);
        if (H.pv_cmd[i] < 0)
            return -1;
    }
    return 0;
}

static inline int h_fakedm_init(PlcContext *ctx, void *user)
{
    int k = (int)(size_t)user;
    void *w;
    int h = plc_pv_declare_typed(ctx, k == 0 ? MODEL_PV_DM1 : MODEL_PV_DM2, &model_type_output,
                                 "", 0, NULL);
    if (h < 0 || plc_pv_edit(ctx, h, &model_type_output, &w) != 0)
        return -1;
    H.dm_pv[k] = w;
    return 0;
}

/* Publishes what the test set, tagged with the newest setpoint seq it saw. */
static inline void h_fakedm_cyclic(PlcContext *ctx, void *user)
{
    int k = (int)(size_t)user;
    const void *v;
    uint64_t seq = 0;
    int32_t sel = 0;
    if (plc_pv_view(ctx, plc_pv_find(ctx, MODEL_PV_SETPOINT), &model_type_setpoint, &v) == 0) {
        seq = ((const ModelSetpoint *)v)->seq;
        sel = ((const ModelSetpoint *)v)->model;
    }
    *H.dm_pv[k] = H.dm_out[k];
    H.dm_pv[k]->seq = seq;
    H.dm_pv[k]->active = sel == (k == 0 ? MODEL_SEL_DM1 : MODEL_SEL_DM2);
    H.dm_pv[k]->cycle_ns = plc_cycle_time_ns(ctx);   /* as model_program publishes it */
    if (H.dm_tau_per_seq != 0.0)   /* a torque that names its seq: tau[i] = (i + 1) c seq */
        for (int i = 0; i < 4; i++)
            H.dm_pv[k]->tau[i] = (i + 1) * H.dm_tau_per_seq * (double)seq;
}

static inline int h_class_index(int class_no)
{
    return H.cfg.cls[class_no - 1].defined ? class_no - 1 : -1;
}

/* retain: a RETAIN file to restore (warm) before the first cycle, or NULL. */
static inline void h_start_retain(const char *table, const char *retain)
{
    static const PlcProgram fakebus = {"FakeBus", h_fakebus_init, NULL, NULL, NULL};
    static const PlcProgram dm1 = {"FakeDM1", h_fakedm_init, h_fakedm_cyclic, NULL, (void *)0};
    static const PlcProgram dm2 = {"FakeDM2", h_fakedm_init, h_fakedm_cyclic, NULL, (void *)1};
    char err[PLC_ERR_MAX + 128], name[PLC_PV_NAME_MAX];
    memset(&H, 0, sizeof H);
    H.twin = strstr(table, "driver = twin") != NULL;
    plc_registry_clear();
    plc_io_registry_clear();
    if (H.twin) {
        assert_non_null(h_register_io);
        assert_int_equal(h_register_io(), PLC_OK);
    }
    assert_int_equal(plc_app_register(), 0);
    assert_int_equal(plc_register_program(&fakebus), 0);
    assert_int_equal(plc_register_program(&dm1), 0);
    assert_int_equal(plc_register_program(&dm2), 0);
    if (h_extra)
        assert_int_equal(plc_register_program(h_extra), 0);
    app_params_set_validator(NULL); /* the application's own: robot_param_validate */
    H.rt = plc_test_create(&H.cfg, table, 1, 0);
    H.rt->log_file = h_log;
    for (int i = 0; i < AXIS_COUNT && !H.twin; i++) {
        fake_drive_init(&H.drv[i], 0.0);   /* at home: every theta = 0 */
        H.drv[i].tau = H_DRIVE_TAU;
        H.pv_bus[i] = plc_client_declare(H.rt, drive_status_pv[i], &drive_status_type, "", 0, &H.drv[i].out);
        assert_true(H.pv_bus[i] >= 0);
    }
    H.pv_command = plc_client_declare(H.rt, MAIN1_COMMAND_PV, &main_command_type, "", 0, NULL);
    H.pv_prq = plc_client_declare(H.rt, APP_PARAM_REQUEST_PV, &app_param_request_type, "", 0, NULL);
    assert_true(H.pv_command >= 0 && H.pv_prq >= 0);
    if (retain)
        assert_int_equal(plc_runtime_set_retain(H.rt, retain, 0, 0), 0);
    if (plc_runtime_init(H.rt, err, sizeof err) != 0)
        fail_msg("init: %s", err);
    for (int i = 0; i < AXIS_COUNT; i++) {
        snprintf(name, sizeof name, "Axis_0%d.state", i);
        H.pv_state[i] = plc_client_find(H.rt, name);
    }
    H.pv_reply = plc_client_find(H.rt, MAIN1_REPLY_PV);
    H.pv_status = plc_client_find(H.rt, MAIN1_STATUS_PV);
    H.pv_param = plc_client_find(H.rt, MODEL_PV_PARAM);
    H.pv_errors = plc_client_find(H.rt, ERROR_LIST_PV);
    H.pv_estatus = plc_client_find(H.rt, ERROR_STATUS_PV);
    H.pv_initial = plc_client_find(H.rt, MODEL_PV_INITIAL_REQUEST);
    assert_true(H.pv_reply >= 0 && H.pv_status >= 0 && H.pv_param >= 0 && H.pv_errors >= 0 &&
                H.pv_estatus >= 0 && H.pv_initial >= 0);
    H.c3 = h_class_index(3);
    H.c5 = h_class_index(5);
    H.c8 = h_class_index(8);
}

static inline void h_start(const char *table)
{
    h_start_retain(table, NULL);
}

static inline void h_finish(void)
{
    plc_runtime_exit(H.rt);
    plc_runtime_destroy(H.rt);
    plc_registry_clear();
}

/* The started runtime on the emulated X20CP1486 timeline for `seconds` of virtual time, the
 * test's script `between` run at every bus instant (the twin's tests: h_register_io set). */
static inline void h_emulate(PlcBetweenFn between, double seconds)
{
    plc_runtime_set_between(H.rt, between, NULL);
    PlcRunLimits lim = {0, (int64_t)(seconds * 1e9), NULL};
    assert_int_equal(plc_emulate_run(H.rt, &lim, NULL), 0);
}

static inline void h_run_class(int c, uint64_t cycle)
{
    plc_class_begin(H.rt, c, cycle, (int64_t)(H.cycle - 1) * 400000);
    for (int s = 0; s < H.cfg.cls[c].nprograms; s++)
        plc_class_run_program(H.rt, c, s);
    plc_class_end(H.rt, c);
}

/* One bus cycle, then one class-#1 cycle; classes #3, #5 and #8 at their own rates (every
 * 8, 156, 1250 class-#1 cycles), after class #1 as on the emulated timeline. */
static inline void h_cycle(void)
{
    if (H.twin) {   /* the emulated timeline's order: the bus cycle, then class #1 */
        plc_io_bus_cycle(H.rt, (int64_t)H.cycle * 400000);
        H.cycle++;
        h_run_class(0, H.cycle);
        return;
    }
    PlcTx tx;
    assert_int_equal(plc_client_begin(H.rt, &tx), PLC_OK);
    for (int i = 0; i < AXIS_COUNT; i++) {
        DriveCommand c;
        DriveStatus s;
        assert_int_equal(plc_client_read(H.rt, H.pv_cmd[i], &drive_command_type, &c), 0);
        fake_drive_step(&H.drv[i], &c, &s, H_T);
        assert_int_equal(plc_client_tx_write(&tx, H.pv_bus[i], &drive_status_type, &s), 0);
    }
    assert_int_equal(plc_client_commit(&tx), PLC_OK);
    H.cycle++;
    h_run_class(0, H.cycle);
    if (H.c3 >= 0 && H.cycle % 8 == 1)
        h_run_class(H.c3, H.cycle / 8 + 1);
    if (H.c5 >= 0 && H.cycle % 156 == 1)
        h_run_class(H.c5, H.cycle / 156 + 1);
    if (H.c8 >= 0 && H.cycle % 1250 == 1)
        h_run_class(H.c8, H.cycle / 1250 + 1);
}

static inline void h_cycles(int n)
{
    for (int k = 0; k < n; k++)
        h_cycle();
}

static inline MainStatus h_status(void)
{
    MainStatus s;
    assert_int_equal(plc_client_read(H.rt, H.pv_status, &main_status_type, &s), 0);
    return s;
}

static inline MainReply h_reply(void)
{
    MainReply r;
    assert_int_equal(plc_client_read(H.rt, H.pv_reply, &main_reply_type, &r), 0);
    return r;
}

static inline AxisState h_axis(int i)
{
    AxisState s;
    assert_int_equal(plc_client_read(H.rt, H.pv_state[i], &axis_state_type, &s), 0);
    return s;
}

static inline ErrorList h_errors(void)
{
    ErrorList l;
    assert_int_equal(plc_client_read(H.rt, H.pv_errors, &error_list_type, &l), 0);
    return l;
}

static inline void h_write_command(const MainCommand *c)
{
    PlcTx tx;
    assert_int_equal(plc_client_begin(H.rt, &tx), PLC_OK);
    assert_int_equal(plc_client_tx_write(&tx, H.pv_command, &main_command_type, c), PLC_OK);
    assert_int_equal(plc_client_commit(&tx), PLC_OK);
}

/* Writes c with a new counter (one transaction) and runs cycles until Main1 has answered
 * it, at most max_cycles; the reply. */
static inline MainReply h_send(MainCommand c, int max_cycles)
{
    c.counter = ++H.counter;
    h_write_command(&c);
    for (int k = 0; k < max_cycles; k++) {
        h_cycle();
        MainReply r = h_reply();
        if (r.ack_counter == c.counter)
            return r;
    }
    fail_msg("command %d (counter %u) not answered in %d cycles", c.code, c.counter, max_cycles);
    return h_reply();
}

/* Commands from a callback between instants (plc_runtime_set_between), where a test cannot
 * wait in h_send: h_post writes c with a new counter, h_posted_acked says once that Main1 has
 * answered the last one posted. */
static inline void h_post(MainCommand c)
{
    c.counter = ++H.counter;
    h_write_command(&c);
    H.posted = c.counter;
}

static inline int h_posted_acked(void)
{
    if (H.posted && h_reply().ack_counter == H.posted) {
        H.posted = 0;
        return 1;
    }
    return 0;
}

/* table, and when fault_cycle is not 0 a [fault] section that makes Main1 900 us late in
 * class-#1 cycle fault_cycle (the injected cycle-time violation of the safe-stop tests). */
static inline void h_table_with_overrun(char *buf, size_t size, const char *table,
                                        uint64_t fault_cycle)
{
    int n = snprintf(buf, size, "%s", table);
    assert_true(n > 0 && (size_t)n < size);
    if (fault_cycle)
        assert_true((size_t)snprintf(buf + n, size - (size_t)n,
                                     "[fault]\nprogram = Main1\nextra = 900 us\ncycles = %llu\n",
                                     (unsigned long long)fault_cycle) < size - (size_t)n);
}

static inline MainReply h_code(int32_t code)
{
    return h_send((MainCommand){.code = code}, 10);
}

/* Runs until Main1's state is `state` (at most max_cycles); the cycles it took. */
static inline int h_until_state(int state, int max_cycles)
{
    for (int k = 1; k <= max_cycles; k++) {
        h_cycle();
        if (h_status().state == state)
            return k;
    }
    fail_msg("state %s not reached in %d cycles (in %s)", main_state_name(state), max_cycles,
             main_state_name(h_status().state));
    return -1;
}

/* Motors on (8.3 through the axis layer) and the feed-forward source. */
static inline void h_motors_on(int32_t ff)
{
    MainReply r = h_code(CMD_MOTORS_ON);
    assert_true(r.accepted);
    for (int k = 0; k < 2500 && !h_status().motors_on; k++)   /* 1 s */
        h_cycle();
    MainStatus s = h_status();
    if (!s.motors_on)
        fail_msg("motors not on: %s", s.message);
    r = h_send((MainCommand){.code = CMD_FF_SOURCE, .ff = ff, .switchspeed = 0.5}, 10);
    if (!r.accepted)
        fail_msg("ff source refused: %s", r.reason);
}

static inline MainReply h_move(double x, double y, double z, double acc)
{
    return h_send((MainCommand){.code = CMD_MOVE, .target = {x, y, z}, .acc = acc}, 10);
}

#endif
