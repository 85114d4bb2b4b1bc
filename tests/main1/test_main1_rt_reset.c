/* test_main1_rt_reset.c -- leaving service mode in real time with the application: Main1,
 * ErrorHandling and the axis layer in class #1 (plc_rt_run: SCHED_FIFO threads when
 * permitted) against the digital twin on the bus thread, commanded by a client thread as an
 * HMI would. At rest, a program of class #1 blocks 240 ms on purpose: service mode, the
 * twin's drives quick-stop and switch off; the client resets the runtime, Main1's RESET and
 * MOTORS_ON re-power the axes, and a move reaches its target. Outcomes only: no timing is
 * asserted. Class #1's budget is 80 ms (cycle 0.4 ms + tolerance 79.6 ms), as in
 * test_plc_rt's overrun tests: above a loaded VM's host stalls, far below the 240 ms; a run
 * a host stall disturbed (a violation not planned, or a lag-error stop of the move in a run
 * with a start over 1 ms late or a late bus cycle) is repeated, at most 3 runs, the last one
 * asserted. */
#define _GNU_SOURCE /* flock (plc_rt_lock.h) */
#include <math.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "drive/drive_frame_types.h"
#include "plc_runtime/plc_app.h"
#include "plc_runtime/plc_client.h"
#include "plc_runtime/plc_iodriver.h"
#include "plc_runtime/plc_rt.h"
#include "services/command/main1_client.h"
#include "twin/twin.h"
#include "tasks/main/error_interface.h"
#include "tasks/main/main1_interface.h"
#include "tests/plc_runtime/plc_rt_lock.h"
#include "tests/plc_runtime/plc_test.h"

#define MS 1000000LL
#define STALL_MS 240
#define REACH_TOL_M 1e-4 /* as tests/main1/test_main1_twin.c: resolver + settling */
#define RT_ATTEMPTS 3
#define MOVE_ERROR "the move stopped by an error"

static const char *const TABLE =
    "[system]\nreaction = service\n"
    "[class 1]\ncycle = 0.4 ms\ntolerance = 79.6 ms\n"
    "programs = AxisConfig, Main1, Axis_00, Axis_01, Axis_02, Axis_03, ErrorHandling, Stall\n"
    "[io]\ndriver = twin\ndrive_params = twin/acopos.params\n";
static const double TARGET[3] = {0.0, -0.8, 0.0}; /* m: inside the workspace, off home */

static volatile int stall_request;   /* the client asks Stall to block once */
static volatile uint64_t stall_cycle; /* the class-#1 cycle it blocked */

static void stall_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    if (!__atomic_exchange_n(&stall_request, 0, __ATOMIC_ACQ_REL))
        return;
    __atomic_store_n(&stall_cycle, plc_cycle_count(ctx), __ATOMIC_RELEASE);
    struct timespec ts = {0, STALL_MS * MS};
    nanosleep(&ts, NULL); /* the overrun on purpose: blocking is what cyclic code must not */
}

typedef struct Client {
    PlcRuntime *rt;
    Main1Client main1;
    int pv_status, pv_errors, pv_st[4];
    volatile int stop;          /* ends plc_rt_run */
    const char *failed;         /* the step that did not happen, or NULL */
    int all_off;                /* every drive off with QUICKSTOP in service mode */
    int reset_rc;
    int safe_stop_listed;
    int reached;
    double final_error_m;
} Client;

static void sleep_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

static MainStatus status(Client *c)
{
    MainStatus s;
    memset(&s, 0, sizeof s);
    plc_client_read(c->rt, c->pv_status, &main_status_type, &s);
    return s;
}

/* Sends a command and waits (at most 1 s) for its answer: 1 accepted, 0 not. */
static int command(Client *c, MainCommand m)
{
    MainReply r;
    if (main1_client_send(&c->main1, &m, 1000000000LL, &r) != MAIN1_ANSWERED)
        return 0;
    if (!r.accepted)
        print_message("command %d refused: %s\n", m.code, r.reason);
    return r.accepted;
}

/* Motors on, waited for (the 8.3 sequence: at most 5 s). */
static int motors_on(Client *c)
{
    if (!command(c, (MainCommand){.code = CMD_MOTORS_ON}))
        return 0;
    for (int k = 0; k < 5000; k++) {
        MainStatus s = status(c);
        if (s.motors_on && !s.error)
            return 1;
        sleep_ms(1);
    }
    return 0;
}

static int drives_off(Client *c)
{
    int off = 1;
    for (int i = 0; i < 4; i++) {
        DriveStatus st;
        memset(&st, 0, sizeof st);
        plc_client_read(c->rt, c->pv_st[i], &drive_status_type, &st);
        off &= !(st.status & DRIVE_ST_ENABLED) && (st.status & DRIVE_ST_QUICKSTOP) != 0;
    }
    return off;
}

static const char *script(Client *c)
{
    sleep_ms(50);
    if (!motors_on(c))
        return "motors on";
    sleep_ms(100);
    __atomic_store_n(&stall_request, 1, __ATOMIC_RELEASE);
    int k;
    for (k = 0; k < 2000 && !plc_client_service_mode(c->rt); k++)
        sleep_ms(1);
    if (k == 2000)
        return "service mode after the stall";
    /* The bus runs on: the twin's drives quick-stop from rest and switch off. */
    for (k = 0; k < 1000 && !c->all_off; k++) {
        c->all_off = drives_off(c);
        sleep_ms(1);
    }
    sleep_ms(50);
    c->reset_rc = plc_client_service_reset(c->rt);
    if (c->reset_rc != PLC_OK)
        return "service reset";
    /* Class #1 runs again (once its blocked cycle has ended): ErrorHandling lists the safe
     * stop, Main1 goes to STATE_ERROR; the operator sees it, then resets the application. */
    for (k = 0; k < 2000 && !(c->safe_stop_listed && status(c).error); k++) {
        ErrorList l;
        if (plc_client_read(c->rt, c->pv_errors, &error_list_type, &l) == PLC_OK)
            for (uint32_t i = 0; i < l.count && i < ERROR_LIST_MAX; i++)
                c->safe_stop_listed |= l.entry[i].code == ERR_CODE_SAFE_STOP;
        sleep_ms(1);
    }
    if (k == 2000)
        return "the safe stop listed, Main1 in STATE_ERROR";
    if (!command(c, (MainCommand){.code = CMD_RESET}))
        return "Main1 RESET";
    sleep_ms(20);
    if (!status(c).motors_on && !motors_on(c))
        return "motors on after the reset";
    if (!command(c, (MainCommand){.code = CMD_MOVE, .target = {TARGET[0], TARGET[1], TARGET[2]},
                                  .acc = 20.0})) /* slow: less lag from a host stall */
        return "move after the reset";
    int moved = 0;
    for (k = 0; k < 5000; k++) {
        MainStatus s = status(c);
        moved |= s.state != STATE_WAIT;
        if (s.error)
            return MOVE_ERROR;
        if (moved && s.state == STATE_WAIT)
            break;
        sleep_ms(1);
    }
    if (k == 5000)
        return "the move's end";
    sleep_ms(100); /* settle at the target */
    MainStatus s = status(c);
    c->final_error_m = sqrt(pow(s.p_act[0] - TARGET[0], 2) + pow(s.p_act[1] - TARGET[1], 2) +
                            pow(s.p_act[2] - TARGET[2], 2));
    c->reached = s.state == STATE_WAIT && !s.error;
    return NULL;
}

static void *client_main(void *arg)
{
    Client *c = arg;
    c->failed = script(c);
    __atomic_store_n(&c->stop, 1, __ATOMIC_RELEASE);
    return NULL;
}

static PlcRuntime *run_once(PlcConfig *cfg, Client *c)
{
    static const PlcProgram stall = {"Stall", NULL, stall_cyclic, NULL, NULL};
    char err[PLC_ERR_MAX + 128];
    plc_registry_clear();
    plc_io_registry_clear();
    assert_int_equal(twin_register(), PLC_OK);
    assert_int_equal(plc_app_register(), 0);
    assert_int_equal(plc_register_program(&stall), 0);
    stall_request = 0;
    stall_cycle = 0;
    PlcRuntime *rt = plc_test_create(cfg, TABLE, 0, 0);
    memset(c, 0, sizeof *c);
    c->rt = rt;
    assert_int_equal(main1_client_declare(&c->main1, rt), PLC_OK);
    if (plc_runtime_init(rt, err, sizeof err) != 0)
        fail_msg("init: %s", err);
    c->pv_status = plc_client_find(rt, MAIN1_STATUS_PV);
    c->pv_errors = plc_client_find(rt, ERROR_LIST_PV);
    assert_true(main1_client_bind(&c->main1) == PLC_OK && c->pv_status >= 0 && c->pv_errors >= 0);
    for (int i = 0; i < 4; i++) {
        c->pv_st[i] = plc_client_find(rt, drive_status_pv[i]);
        assert_true(c->pv_st[i] >= 0);
    }
    pthread_t th;
    assert_int_equal(pthread_create(&th, NULL, client_main, c), 0);
    PlcRunLimits lim = {0, 30000 * MS, &c->stop}; /* the script ends it (~2 s) */
    PlcRtReport rep;
    assert_int_equal(plc_rt_run(rt, &lim, NULL, &rep), 0);
    __atomic_store_n(&c->stop, 1, __ATOMIC_RELEASE);
    assert_int_equal(pthread_join(th, NULL), 0);
    return rt;
}

static void test_reset_then_move_in_real_time(void **state)
{
    (void)state;
    static PlcConfig cfg;
    static Client c;
    PlcRuntime *rt = NULL;
    /* A host stall past the 80 ms budget adds a violation the test did not plant: such a run
     * says nothing about the reset, so it is repeated (at most RT_ATTEMPTS runs in all). */
    for (int attempt = 1; attempt <= RT_ATTEMPTS; attempt++) {
        if (rt) {
            plc_runtime_exit(rt);
            plc_runtime_destroy(rt);
        }
        rt = run_once(&cfg, &c);
        /* A shorter stall (> 1 ms late start) while the arms move fast stops the move by a
         * lag error (at v rad/s, a frozen set position lags v * stall): the host's, too; so
         * does a stall of the bus thread, which class #1's latency does not see (a bus cycle
         * finished after the class-#1 release it fed, or a bus slot missed). */
        uint64_t bus_late = rt->io ? rt->io->late + rt->io->skipped : 0;
        int stalled_move = c.failed && strcmp(c.failed, MOVE_ERROR) == 0 &&
                           (rt->prof[0].latency.max_ns > 1 * MS || bus_late > 0);
        if (rt->violations == 1 && rt->viol[0].cycle == stall_cycle && !stalled_move)
            break;
        print_message("host stall: %llu violation(s), the planned one on cycle %llu, max start "
                      "latency %.1f ms, bus late / skipped %llu, failed step: %s; again\n",
                      (unsigned long long)rt->violations, (unsigned long long)stall_cycle,
                      (double)rt->prof[0].latency.max_ns / 1e6, (unsigned long long)bus_late,
                      c.failed ? c.failed : "none");
    }
    print_message("failed step: %s; reset %d; drives off %d; safe stop listed %d; final error "
                  "%.2e m\n", c.failed ? c.failed : "none", c.reset_rc, c.all_off,
                  c.safe_stop_listed, c.final_error_m);
    assert_null(c.failed);
    assert_int_equal(rt->violations, 1);         /* the planned one, the cycle that blocked */
    assert_int_equal(rt->viol[0].cycle, stall_cycle);
    assert_int_equal(rt->service_resets, 1);
    assert_false(rt->service_mode);
    assert_true(c.all_off);                      /* the twin was told: quick stop, drives off */
    assert_int_equal(c.reset_rc, PLC_OK);
    assert_true(c.safe_stop_listed);             /* reported to the application */
    assert_true(c.reached);                      /* the robot moves again ... */
    assert_true(c.final_error_m < REACH_TOL_M);  /* ... to its target */
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
    plc_registry_clear();
    plc_io_registry_clear();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reset_then_move_in_real_time),
    };
    plc_rt_lock();
    return cmocka_run_group_tests(tests, NULL, NULL);
}
