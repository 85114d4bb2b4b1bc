/* bench_axis.c -- the four Axis programs under the runtime (emulated, class #1 with
 * AxisConfig and a commanding program) against four fake drives: motors on in the 8.3
 * order, homing, then CYCLES bus cycles of a cyclic move on every axis with feed-forward.
 * bench_axis.sh counts the instructions of the Axis programs' cyclic function (callgrind).
 * usage: bench_axis [CYCLES]   prints the axes' final states */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plc_runtime/plc_app.h"
#include "plc_runtime/plc_runtime.h"
#include "tasks/axis_interface.h"
#include "drive/drive_frame_types.h"
#include "tests/motion/fake_drive.h"

#define T 0.0004

static PlcConfig cfg;
static PlcRuntime *rt;
static FakeDrive drv[AXIS_COUNT];
static int pv_cmd[AXIS_COUNT], pv_status[AXIS_COUNT], pv_state[AXIS_COUNT];
static AxisRequest want[AXIS_COUNT], *request[AXIS_COUNT];
static uint64_t cycle;

static int fakebus_init(PlcContext *ctx, void *user)
{
    (void)user;
    for (int i = 0; i < AXIS_COUNT; i++) {
        if ((pv_cmd[i] = plc_pv_declare_typed(ctx, drive_command_pv[i], &drive_command_type, "", 0, NULL)) < 0)
            return -1;
    }
    return 0;
}

static int commander_init(PlcContext *ctx, void *user)
{
    (void)user;
    char name[PLC_PV_NAME_MAX];
    for (int i = 0; i < AXIS_COUNT; i++) {
        void *p;
        snprintf(name, sizeof name, "Axis_0%d.request", i);
        if (plc_pv_edit(ctx, plc_pv_find(ctx, name), &axis_request_type, &p) != 0)
            return -1;
        request[i] = p;
    }
    return 0;
}

static void commander_cyclic(PlcContext *ctx, void *user)
{
    (void)ctx;
    (void)user;
    for (int i = 0; i < AXIS_COUNT; i++)
        *request[i] = want[i];
}

static void run_cycles(int n)
{
    for (int k = 0; k < n; k++) {
        PlcTx tx;
        plc_client_begin(rt, &tx);
        for (int i = 0; i < AXIS_COUNT; i++) {
            DriveCommand c;
            DriveStatus s;
            plc_client_read(rt, pv_cmd[i], &drive_command_type, &c);
            fake_drive_step(&drv[i], &c, &s, T);
            plc_client_tx_write(&tx, pv_status[i], &drive_status_type, &s);
        }
        plc_client_commit(&tx);
        cycle++;
        plc_class_begin(rt, 0, cycle, (int64_t)cycle * 400000);
        for (int s = 0; s < cfg.cls[0].nprograms; s++)
            plc_class_run_program(rt, 0, s);
        plc_class_end(rt, 0);
    }
}

int main(int argc, char **argv)
{
    static const PlcProgram fakebus = {"FakeBus", fakebus_init, NULL, NULL, NULL};
    static const PlcProgram commander = {"Commander", commander_init, commander_cyclic, NULL, NULL};
    long cycles = argc > 1 ? strtol(argv[1], NULL, 10) : 2500;
    char err[PLC_ERR_MAX + 128], name[PLC_PV_NAME_MAX];
    ParseError perr;
    if (cycles < 1 || plc_app_register() != 0 || plc_register_program(&fakebus) != 0 ||
        plc_register_program(&commander) != 0)
        return 2;
    if (plc_config_parse_string(&cfg, "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
                                "programs = FakeBus, AxisConfig, Commander, Axis_00, Axis_01, "
                                "Axis_02, Axis_03\n", "bench", &perr) != 0)
        return 2;
    if (!(rt = plc_runtime_create_ex(&cfg, 1, 0, err, sizeof err)))
        return fprintf(stderr, "bench_axis: %s\n", err), 2;
    rt->log_file = NULL;
    for (int i = 0; i < AXIS_COUNT; i++) {
        fake_drive_init(&drv[i], 0.0);
        pv_status[i] = plc_client_declare(rt, drive_status_pv[i], &drive_status_type, "", 0, &drv[i].out);
    }
    if (plc_runtime_init(rt, err, sizeof err) != 0)
        return fprintf(stderr, "bench_axis: %s\n", err), 2;
    want[0].power = 1;
    run_cycles(5);
    for (int i = 1; i < AXIS_COUNT; i++)
        want[i].power = 1;
    run_cycles(5);
    for (int i = 0; i < AXIS_COUNT; i++)
        want[i].home = 1;
    run_cycles(5);
    for (int i = 0; i < AXIS_COUNT; i++) {
        want[i].home = 0;
        want[i].cyclic = 1;
    }
    for (long k = 0; k < cycles; k++) {   /* 1 rad amplitude at 2 Hz: 12.6 rad/s peak */
        double s = sin(2.0 * 3.14159265358979323846 * 2.0 * T * (double)k);
        for (int i = 0; i < AXIS_COUNT; i++) {
            want[i].s_set = s;
            want[i].torque_load = 0.1 * s;
        }
        run_cycles(1);
    }
    for (int i = 0; i < AXIS_COUNT; i++) {
        AxisState st;
        snprintf(name, sizeof name, "Axis_0%d.state", i);
        pv_state[i] = plc_client_find(rt, name);
        plc_client_read(rt, pv_state[i], &axis_state_type, &st);
        printf("Axis_0%d state %d cyclic_active %d error %u\n", i, st.state, st.cyclic_active,
               st.error_id);
    }
    printf("cycles %llu\n", (unsigned long long)cycle);
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
    return 0;
}
