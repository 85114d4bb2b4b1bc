/* test_twin_driver.c -- the twin as the runtime's I/O driver "twin": the bus variables it
 * declares, the round trip through class #1 on the emulated timeline (a command of cycle m is
 * seen in the status of cycle m+4), byte-identical emulated runs, its refusals, and the safe
 * stop in service mode (the common ramp, its fallbacks). */
#define _GNU_SOURCE /* open_memstream */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "drive/drive_frame_types.h"
#include "plc_runtime/plc_emulate.h"
#include "plc_runtime/plc_runtime.h"
#include "twin/twin.h"
#include "tests/plc_runtime/plc_test.h"

#define MAXC 4000

/* A class-#1 program: enables all four drives in cycle ENABLE_CYCLE (set position = the
 * actual one then, brakes released), and records what it latched. */
#define ENABLE_CYCLE 10
static int h_cmd[4], h_st[4];
static DriveStatus seen[MAXC][4];
static int nseen;
/* rad/s motor per axis: from cycle ENABLE_CYCLE + 10 the set positions move at these speeds
 * (0: the drives hold, as the other tests want) */
static double hold_speed[4];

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
    for (int i = 0; i < 4; i++) {
        const DriveStatus *st;
        DriveCommand *cmd;
        assert_int_equal(plc_pv_view(ctx, h_st[i], &drive_status_type, (const void **)&st), 0);
        assert_int_equal(plc_pv_edit(ctx, h_cmd[i], &drive_command_type, (void **)&cmd), 0);
        if (nseen < MAXC)
            seen[nseen][i] = *st;
        if (k == ENABLE_CYCLE) {
            cmd->s_set = st->s_act;
            cmd->control = DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE;
        }
        if (k > ENABLE_CYCLE + 10)
            cmd->s_set += hold_speed[i] * 400e-6;
    }
    nseen++;
}

static int setup(void **state)
{
    (void)state;
    plc_registry_clear();
    plc_io_registry_clear();
    nseen = 0;
    memset(hold_speed, 0, sizeof hold_speed);
    assert_int_equal(twin_register(), PLC_OK);
    PlcProgram p = {"Hold", hold_init, hold_cyclic, NULL, NULL};
    assert_int_equal(plc_register_program(&p), PLC_OK);
    return 0;
}

#define TABLE(io_extra)                                                                      \
    "[system]\ntick = 400 us\ncost_model = fixed\ncost = 50 us\n"                            \
    "[class 1]\ncycle = 400 us\ntolerance = 400 us\nprograms = Hold\n"                       \
    "[io]\ndriver = twin\ndrive_params = twin/acopos.params\n" io_extra

static PlcConfig cfg;

/* Class-#1 cycle m writes ENABLE; the bus takes it at the release of cycle m+1, the drive
 * acts one bus cycle later (at the release of m+2) and its status, measured a bus cycle after
 * that, reaches class #1 one bus cycle later still: cycle m+4 is the first to see ENABLED. */
static void test_round_trip(void **state)
{
    (void)state;
    PlcRuntime *rt = plc_test_start(&cfg, TABLE(""), 1, 0);
    PlcRunLimits lim = {400, 0, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), 0);
    assert_int_equal(nseen, 400);
    assert_int_equal(rt->io->cycles, 400);
    for (int k = 1; k <= nseen; k++)
        for (int i = 0; i < 4; i++) {
            int enabled = (seen[k - 1][i].status & DRIVE_ST_ENABLED) != 0;
            if (enabled != (k >= ENABLE_CYCLE + 4))
                fail_msg("class-#1 cycle %d, axis %d: ENABLED %d (ENABLE written in cycle %d)", k,
                         i + 1, enabled, ENABLE_CYCLE);
            assert_false(seen[k - 1][i].status & DRIVE_ST_FAULT);
        }
    /* Emulated, the twin's time is the bus's at every bus cycle. */
    assert_int_equal(((Twin *)*(Twin **)rt->io->drv.user)->stats.time_slips, 0);
    assert_int_equal(((Twin *)*(Twin **)rt->io->drv.user)->t_ns, 400 * 400000LL);
    /* The first status class #1 sees is measured (power on before the PLC): READY. */
    assert_true(seen[0][0].status & DRIVE_ST_READY);
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
}

/* Two emulated runs of the twin holding four axes: the profile and every latched status
 * byte-identical. */
static char *one_run(size_t *len)
{
    setup(NULL);
    PlcRuntime *rt = plc_test_start(&cfg, TABLE(""), 1, 0);
    PlcRunLimits lim = {MAXC, 0, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), 0);
    char *buf = NULL;
    FILE *m = open_memstream(&buf, len);
    plc_profile_print(m, rt);
    fwrite(seen, sizeof seen[0], (size_t)nseen, m);
    fclose(m);
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
    return buf;
}

static void test_deterministic(void **state)
{
    (void)state;
    size_t n1, n2;
    char *a = one_run(&n1), *b = one_run(&n2);
    assert_int_equal(n1, n2);
    assert_memory_equal(a, b, n1);
    free(a);
    free(b);
}

static void expect_refusal(const char *text, const char *what)
{
    char err[1024];
    PlcRuntime *rt = plc_test_create(&cfg, text, 1, 0);
    assert_int_equal(plc_runtime_init(rt, err, sizeof err), -1);
    if (!strstr(err, what))
        fail_msg("expected '%s' in '%s'", what, err);
    assert_int_equal(rt->pv.count, 0); /* nothing declared, nothing started */
    plc_runtime_destroy(rt);
}

static void test_refusals(void **state)
{
    (void)state;
    expect_refusal(TABLE("speed = 1\n"), "unknown option 'speed' (drive_params, plant, theta0, safe_stop)");
    expect_refusal(TABLE("safe_stop = ramp\n"), "safe_stop: 'ramp' is neither path");
    expect_refusal(TABLE("theta0 = 0, 0, 0\n"), "theta0: '0, 0, 0' is not four numbers");
    expect_refusal(TABLE("plant = /nonexistent/plant.params\n"), "plant: /nonexistent/plant.params");
    expect_refusal("[system]\ntick = 400 us\n[class 1]\ncycle = 800 us\ntolerance = 800 us\n"
                   "programs = Hold\n[io]\ndriver = twin\n", "it needs 400000 ns");
    expect_refusal("[system]\ntick = 400 us\n[class 1]\ncycle = 400 us\ntolerance = 400 us\n"
                   "programs = Hold\n[io]\ndriver = twin\ndrive_params = /nonexistent.params\n",
                   "drive_params: /nonexistent.params");
    /* the options taken: another plant file (the x3 torque constant of 10.1) and a pose */
    PlcRuntime *rt = plc_test_start(&cfg, TABLE("plant = twin/examples/plant-kt3.params\n"
                                                "theta0 = 0.1, -0.2, 0.3, 0.5\n"), 1, 0);
    const Twin *tw = *(Twin **)rt->io->drv.user;
    assert_true(tw->pp.torque_constant[0] == 1.8); /* the file's value, 3 x the drives' 0.6 */
    assert_true(tw->dp.axis[0].torque_constant == 0.6);
    double th[4], dth[4];
    plant_arm_state(tw->plant, th, dth);
    assert_true(th[0] == 0.1 && th[1] == -0.2 && th[2] == 0.3 && th[3] == 0.5);
    assert_int_equal(tw->safe_stop, TWIN_STOP_PATH); /* the default */
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
    rt = plc_test_start(&cfg, TABLE("safe_stop = drive\n"), 1, 0);
    assert_int_equal((*(Twin **)rt->io->drv.user)->safe_stop, TWIN_STOP_DRIVE);
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
    /* theta0 outside the joint limits (ThetaMax 1.6 rad): the plant refuses, naming it */
    expect_refusal(TABLE("theta0 = 2, 0, 0, 0\n"), "plant:");
}

/* The plc binary: `plc drivers` lists twin, `plc vars` shows the bus variables with the
 * driver as owner, an emulated `plc run` with [io] driver = twin runs one bus cycle per
 * class-#1 cycle and writes the driver's line into the profile; `plc config`-style writing
 * is test_plc_iodriver's. */
static void run_plc(const char *args, char *out, size_t len)
{
    const char *build = getenv("BUILD");
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "%s/bin/plc %s 2>&1", build ? build : "build", args);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t n = fread(out, 1, len - 1, p);
    out[n] = '\0';
    pclose(p);
}

static void test_plc_binary(void **state)
{
    (void)state;
    char path[] = "/tmp/test_twin_driver.XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    const char *table = "[system]\ntick = 400 us\ncost_model = fixed\n[class 1]\ncycle = 400 us\n"
                        "tolerance = 400 us\nprograms = Idle\n[program Idle]\nbusy = 20 us\n"
                        "[io]\ndriver = twin\ntheta0 = 0, 0, 0, 0\n";
    assert_int_equal(write(fd, table, strlen(table)), (ssize_t)strlen(table));
    close(fd);
    static char out[16384];
    char args[256];
    run_plc("drivers", out, sizeof out);
    assert_string_equal(out, "twin\n");
    snprintf(args, sizeof args, "vars --config %s", path);
    run_plc(args, out, sizeof out);
    assert_non_null(strstr(out, "gAxis04.status"));
    assert_non_null(strstr(out, "io:twin"));
    assert_non_null(strstr(out, "io-out:twin"));
    snprintf(args, sizeof args, "run --config %s --emulate x20cp1486 --duration 0.1", path);
    run_plc(args, out, sizeof out);
    assert_non_null(strstr(out, "I/O driver twin: 250 bus cycles, 4 inputs, 4 outputs"));
    assert_non_null(strstr(out, "cycle-time violations: 0"));
    unlink(path);
}

/* --- the safe stop in service mode (sync_stop.h, twin.c) ----------------------------------- */

#define SERVICE_AT_NS 200000000LL /* the runtime enters service mode here (the drives moving) */
typedef struct StopWatch {
    int64_t t_service;
    int encoder_axis;            /* >= 0: its resolver fails 4 ms into the stop */
    double s_start[4];           /* rad: the last fresh set positions, from the master's plan */
    double t_still[4];           /* s after service mode: |v_act| first < 1 rad/s */
} StopWatch;
static StopWatch W;

static void stop_between(PlcRuntime *rt, int64_t t, void *user)
{
    (void)user;
    Twin *tw = twin_driver_instance();
    if (t == SERVICE_AT_NS) {
        plc_runtime_enter_service_mode(rt, t);
        W.t_service = t;
    }
    if (!W.t_service || t <= W.t_service)
        return;
    if (W.encoder_axis >= 0 && t == W.t_service + 4000000)
        twin_set_encoder_fault(tw, W.encoder_axis, 1);
    for (int i = 0; i < 4; i++)
        if (W.t_still[i] < 0 && fabs(tw->st_now[i].v_act) < 1.0)
            W.t_still[i] = (double)(t - W.t_service) * 1e-9;
}

static Twin *stop_run(int encoder_axis)
{
    memset(&W, 0, sizeof W);
    W.encoder_axis = encoder_axis;
    for (int i = 0; i < 4; i++)
        W.t_still[i] = -1;
    PlcRuntime *rt = plc_test_start(&cfg, TABLE(""), 1, 0);
    plc_runtime_set_between(rt, stop_between, NULL);
    PlcRunLimits lim = {0, 300000000LL, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), 0);
    assert_true(rt->service_mode);
    static Twin copy; /* the figures, read after the runtime is gone */
    copy = *twin_driver_instance();
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
    return &copy;
}

/* The drives moving at 60, -30, 15, 45 rad/s when service mode comes: the master's common ramp
 * brings every axis down at T_s = 60 / 4000 = 15 ms (acopos.params quickstop_decel), each to
 * s0 + v T_s / 2, then the drives' quick-stop end: held, braked, off. */
static void test_service_common_ramp(void **state)
{
    (void)state;
    const double v[4] = {60.0, -30.0, 15.0, 45.0};
    memcpy(hold_speed, v, sizeof v);
    Twin *tw = stop_run(-1);
    double a_q = tw->dp.axis[0].quickstop_decel, t_s = 60.0 / a_q;
    assert_true(tw->stats.syncstop_stops == 1 && tw->stats.syncstop_fallbacks == 0);
    assert_true(fabs(tw->sync.t_s - t_s) < 0.4e-3 + 1e-12); /* rounded up to a bus cycle */
    for (int i = 0; i < 4; i++) {
        assert_true(fabs(tw->sync.v0[i] - v[i]) < 1e-9);  /* the set speed of the frames */
        /* at zero speed together: below 1 rad/s from T_s (1 - 1/|v|) on (the speed falls
         * linearly), within the bus and frozen frames (4 cycles) and the loops' lag (1/pos_kv) */
        assert_true(W.t_still[i] >= t_s * (1.0 - 1.0 / fabs(v[i])) - 4 * 0.4e-3);
        assert_true(W.t_still[i] <= tw->sync.t_s + 4 * 0.4e-3 + 1.0 / tw->dp.axis[i].pos_kv);
        /* it stands where the ramp ends, within the drive's lag of a 4000 rad/s^2 ramp
         * (5e-3 rad, test_acopos_quickstop) and the brake's hold: 0.02 rad */
        double end = tw->sync.s0[i] + v[i] * tw->sync.t_s / 2;
        assert_true(fabs(tw->st_now[i].s_act - end) < 0.02);
        assert_false(tw->st_now[i].status & (DRIVE_ST_ENABLED | DRIVE_ST_BRAKE_OPEN | DRIVE_ST_FAULT));
        assert_true(tw->st_now[i].status & DRIVE_ST_QUICKSTOP);
    }
}

/* A resolver fault on axis 2 during the ramp: that drive stops by its fault, the master hands
 * the others to their own quick stop at once (the fallback): every one off, no other fault. */
static void test_service_fault_falls_back(void **state)
{
    (void)state;
    const double v[4] = {60.0, -30.0, 15.0, 45.0};
    memcpy(hold_speed, v, sizeof v);
    Twin *tw = stop_run(1);
    assert_true(tw->stats.syncstop_stops == 1 && tw->stats.syncstop_fallbacks == 1);
    assert_int_equal(tw->st_now[1].error_id, DRIVE_ERR_ENCODER);
    for (int i = 0; i < 4; i++) {
        assert_false(tw->st_now[i].status & DRIVE_ST_ENABLED);
        if (i != 1) {
            assert_int_equal(tw->st_now[i].error_id, DRIVE_ERR_NONE);
            assert_true(tw->st_now[i].status & DRIVE_ST_QUICKSTOP);
            assert_true(W.t_still[i] >= 0);
        }
    }
}

/* At rest no fresh frame for longer than SYNC_STOP_STALE_MAX: no plan, the drives' own quick
 * stop (from ~0 rad/s). And safe_stop = drive never plans. */
static void test_service_at_rest_falls_back(void **state)
{
    (void)state;
    Twin *tw = stop_run(-1);
    assert_true(tw->stats.syncstop_stops == 0 && tw->stats.syncstop_fallbacks == 1);
    for (int i = 0; i < 4; i++) {
        assert_false(tw->st_now[i].status & DRIVE_ST_ENABLED);
        assert_true(tw->st_now[i].status & DRIVE_ST_QUICKSTOP);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_round_trip, setup),
        cmocka_unit_test_setup(test_deterministic, setup),
        cmocka_unit_test_setup(test_refusals, setup),
        cmocka_unit_test_setup(test_service_common_ramp, setup),
        cmocka_unit_test_setup(test_service_fault_falls_back, setup),
        cmocka_unit_test_setup(test_service_at_rest_falls_back, setup),
        cmocka_unit_test(test_plc_binary),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
