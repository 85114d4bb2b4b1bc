/* bench_twin_rt.c -- the twin in real time (`make bench`, target bench-twin-rt): the runtime
 * with the I/O driver "twin" on the non-real-time CPU and a tiny class-#1 program that enables
 * the four drives, holds them at their start position for the first half of the run and then
 * moves all four on a 1 Hz sine of 1 rad (motor side). Prints the class-#1 cycle-time
 * violations, its latency, and the driver's late and skipped bus cycles and host time per
 * bus cycle. `bench_twin_rt [SECONDS]` (default 60). Figures of this host, not asserted. */
#define _GNU_SOURCE /* flock (plc_rt_lock.h) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "drive/drive_frame_types.h"
#include "plc_runtime/plc_rt.h"
#include "plc_runtime/plc_runtime.h"
#include "twin/twin.h"
#include "tests/plc_runtime/plc_rt_lock.h"

#define TWO_PI 6.283185307179586

static int h_cmd[4], h_st[4];
static double s0[4];
static uint64_t move_from;  /* class-#1 cycle where the sine starts */
static uint32_t faults;     /* axes seen faulted (bits) */
static uint32_t not_enabled; /* axes not enabled at the end (bits) */

static int hold_init(PlcContext *ctx, void *u)
{
    (void)u;
    for (int i = 0; i < 4; i++) {
        h_cmd[i] = plc_pv_find(ctx, drive_command_pv[i]);
        h_st[i] = plc_pv_find(ctx, drive_status_pv[i]);
        if (h_cmd[i] < 0 || h_st[i] < 0)
            return -1;
    }
    return 0;
}

static void hold_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    uint64_t k = plc_cycle_count(ctx);
    not_enabled = 0;
    for (int i = 0; i < 4; i++) {
        const DriveStatus *st;
        DriveCommand *cmd;
        if (plc_pv_view(ctx, h_st[i], &drive_status_type, (const void **)&st) != 0 ||
            plc_pv_edit(ctx, h_cmd[i], &drive_command_type, (void **)&cmd) != 0)
            return;
        if (k == 2) { /* the first measured status is there from cycle 1 */
            s0[i] = st->s_act;
            cmd->s_set = s0[i];
            cmd->control = DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE;
        }
        if (k >= move_from)
            cmd->s_set = s0[i] + sin(TWO_PI * (double)(k - move_from) * 400e-6);
        if (st->status & DRIVE_ST_FAULT)
            faults |= 1u << i;
        if (!(st->status & DRIVE_ST_ENABLED))
            not_enabled |= 1u << i;
    }
}

static int noio_init(PlcContext *ctx, void *u) { (void)ctx; (void)u; return 0; }

int main(int argc, char **argv)
{
    double seconds = argc > 1 ? atof(argv[1]) : 60;
    if (!(seconds > 0)) {
        fprintf(stderr, "usage: bench_twin_rt [SECONDS]\n");
        return 1;
    }
    move_from = (uint64_t)(seconds / 2 / 400e-6);
    PlcProgram p = {"Hold", hold_init, hold_cyclic, NULL, NULL};
    if (argc > 2 && strcmp(argv[2], "noio") == 0)
        p = (PlcProgram){"Hold", noio_init, NULL, NULL, NULL};
    if (twin_register() != 0 || plc_register_program(&p) != 0)
        return 1;
    /* argv[2] == "noio": the same run without the driver (the host's own stalls). */
    int noio = argc > 2 && strcmp(argv[2], "noio") == 0;
    const char *table = "[system]\ntick = 400 us\nreaction = log\ncpu = 1\nnonrt_cpu = 0\n"
                        "[class 1]\ncycle = 400 us\ntolerance = 400 us\nprograms = Hold\n"
                        "[io]\ndriver = twin\ndrive_params = twin/acopos.params\n";
    char text[1024];
    snprintf(text, sizeof text, "%.*s", noio ? (int)(strstr(table, "[io]") - table) : 1023, table);
    table = text;
    PlcConfig cfg;
    ParseError perr;
    char err[1024];
    if (plc_config_parse_string(&cfg, table, "bench_twin_rt", &perr) != 0)
        return 1;
    PlcRuntime *rt = plc_runtime_create(&cfg, 0, err, sizeof err);
    if (!rt || plc_runtime_init(rt, err, sizeof err) != 0) {
        fprintf(stderr, "bench_twin_rt: %s\n", err);
        return 1;
    }
    plc_rt_lock();
    PlcRunLimits lim = {0, (int64_t)(seconds * 1e9), NULL};
    PlcRtReport rep;
    if (plc_rt_run(rt, &lim, NULL, &rep) != 0)
        return 1;
    const PlcClassProfile *c1 = &rt->prof[0];
    const PlcIoBus *b = rt->io;
    if (!b) {
        printf("without the twin, %.0f s: class #1 %llu cycles, %llu cycle-time violations, "
               "start latency max %.1f us\n", seconds, (unsigned long long)c1->cycles,
               (unsigned long long)c1->violations, c1->latency.max_ns / 1e3);
        return c1->violations ? 2 : 0;
    }
    printf("twin real time, %.0f s (%s, memory %s): four axes holding %.0f s, then a 1 Hz sine\n",
           seconds, rep.realtime ? "SCHED_FIFO" : "ordinary threads: NOT real time",
           rep.locked ? "locked" : "not locked", seconds / 2);
    printf("  class #1: %llu cycles, %llu cycle-time violations, start latency max %.1f us, "
           "response max %.1f us (budget 800 us)\n", (unsigned long long)c1->cycles,
           (unsigned long long)c1->violations, c1->latency.max_ns / 1e3, c1->response.max_ns / 1e3);
    printf("  twin (nonrt_cpu): %llu bus cycles, %llu late, %llu skipped; host time per bus cycle "
           "mean %.1f us, max %.1f us (bus cycle 400 us, slot T/2 = 200 us)\n",
           (unsigned long long)b->cycles, (unsigned long long)b->late,
           (unsigned long long)b->skipped, b->run.n ? (double)b->run.sum_ns / b->run.n / 1e3 : 0,
           b->run.max_ns / 1e3);
    printf("  drives: %s, %s at the end\n", faults ? "FAULTED" : "no fault",
           not_enabled ? "NOT all enabled" : "all four enabled");
    int status = c1->violations || faults || not_enabled ? 2 : 0;
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
    return status;
}
