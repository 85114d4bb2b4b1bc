/* test_plc_failure.c -- the failure channel: a failure raised by a cyclic program is reported
 * on the log, readable by another program (ErrorHandling) and by clients, and its reaction
 * follows severity and [system] failure_reaction: service mode calls the safe-stop hook, on
 * the emulated timeline and in real time. */
#define _GNU_SOURCE /* flock (plc_rt_lock.h) */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "plc_runtime/plc_emulate.h"
#include "plc_runtime/plc_rt.h"
#include "tests/plc_runtime/plc_rt_lock.h"
#include "tests/plc_runtime/plc_test.h"

#define US 1000LL

static PlcConfig cfg;
static PlcSeverity raise_severity;
static uint64_t raise_cycle, raise_count;
static int safe_stops, main_cycles, seen_n;
static PlcFailure seen[4];

static void stop_axes(void *u) { (void)u; safe_stops++; }

static int main_init(PlcContext *ctx, void *u)
{
    (void)u;
    return plc_register_safe_stop(ctx, stop_axes, NULL);
}

/* Main1 meets an inverse kinematics without a solution on cycle raise_cycle. */
static void main_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    main_cycles++;
    if (plc_cycle_count(ctx) != raise_cycle)
        return;
    for (uint64_t i = 0; i < raise_count; i++)
        plc_fail(ctx, raise_severity, -12, "IK has no solution for (%.2f, %.2f, %.2f) m", 0.5,
                 -0.7, (double)i);
}

/* ErrorHandling, after Main1 in the same class, reads the latest failures. */
static void eh_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    seen_n = plc_failures_latest(ctx, seen, 4);
}

static PlcRuntime *start(PlcReaction failure_reaction, PlcSeverity sev, uint64_t cycle,
                         uint64_t count, FILE *log)
{
    char err[PLC_ERR_MAX + 128];
    plc_registry_clear();
    PlcProgram m = {"Main1", main_init, main_cyclic, NULL, NULL};
    PlcProgram e = {"ErrorHandling", NULL, eh_cyclic, NULL, NULL};
    assert_int_equal(plc_register_program(&m), PLC_OK);
    assert_int_equal(plc_register_program(&e), PLC_OK);
    PlcRuntime *rt = plc_test_create(&cfg, "[system]\ncost_model = fixed\ncost = 50 us\n"
                                          "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
                                          "programs = Main1, ErrorHandling\n", 1, 0);
    rt->cfg.failure_reaction = failure_reaction; /* [system] failure_reaction = ... */
    rt->log_file = log;
    raise_severity = sev;
    raise_cycle = cycle;
    raise_count = count;
    safe_stops = main_cycles = seen_n = 0;
    if (plc_runtime_init(rt, err, sizeof err) != 0)
        fail_msg("init: %s", err);
    return rt;
}

static void run(PlcRuntime *rt, uint64_t cycles)
{
    PlcRunLimits lim = {cycles, 0, NULL};
    plc_emulate_run(rt, &lim, NULL);
}

static void test_error_with_service_reaction_stops_safely(void **state)
{
    (void)state;
    FILE *log = tmpfile();
    char text[4096];
    PlcRuntime *rt = start(PLC_REACT_SERVICE, PLC_FAIL_ERROR, 3, 1, log);
    run(rt, 10);
    assert_true(rt->service_mode);
    assert_int_equal(safe_stops, 1);
    assert_int_equal(main_cycles, 3);            /* no cycle after the failing one */
    assert_int_equal(rt->service_ns, 800 * US);  /* raised by Main1 at the start of cycle 3 */
    plc_runtime_exit(rt);
    plc_test_read_log(log, text, sizeof text);
    assert_non_null(strstr(text, "[     0.000800 s] #1 Main1 FAILURE error, status -12: IK has no "
                                 "solution for (0.50, -0.70, 0.00) m; reaction: service mode"));
    assert_non_null(strstr(text, "SERVICE MODE"));
    rt->log_file = NULL;
    plc_runtime_destroy(rt);
}

static void test_error_with_log_reaction_is_read_by_error_handling(void **state)
{
    (void)state;
    FILE *log = tmpfile();
    char text[4096];
    PlcRuntime *rt = start(PLC_REACT_LOG, PLC_FAIL_ERROR, 3, 1, log);
    run(rt, 10);
    assert_false(rt->service_mode);
    assert_int_equal(safe_stops, 0);
    assert_int_equal(main_cycles, 10);
    assert_int_equal(seen_n, 1);
    assert_int_equal(seen[0].seq, 1);
    assert_int_equal(seen[0].task_class, 1);
    assert_string_equal(seen[0].program, "Main1");
    assert_int_equal(seen[0].severity, PLC_FAIL_ERROR);
    assert_int_equal(seen[0].status, -12);
    assert_string_equal(seen[0].msg, "IK has no solution for (0.50, -0.70, 0.00) m");
    PlcFailure f;
    assert_int_equal(plc_client_failures(rt, &f, 1), 1);  /* the HMI sees it too */
    assert_int_equal(f.status, -12);
    plc_test_read_log(log, text, sizeof text);
    assert_non_null(strstr(text, "FAILURE error, status -12: IK has no solution for (0.50, -0.70, "
                                 "0.00) m; reaction: log"));
    rt->log_file = NULL;
    plc_runtime_destroy(rt);
}

static void test_severity_decides_over_the_configuration(void **state)
{
    (void)state;
    PlcRuntime *rt = start(PLC_REACT_SERVICE, PLC_FAIL_WARNING, 2, 1, NULL);
    run(rt, 5);
    assert_false(rt->service_mode);               /* a warning is reported only */
    assert_int_equal(seen_n, 1);
    plc_runtime_destroy(rt);
    rt = start(PLC_REACT_LOG, PLC_FAIL_FATAL, 2, 1, NULL);
    run(rt, 5);
    assert_true(rt->service_mode);                /* fatal: service mode whatever is configured */
    assert_int_equal(safe_stops, 1);
    plc_runtime_destroy(rt);
}

/* More failures in one cycle than the ring keeps: the newest 16 stay readable, newest first,
 * and the supervisor says how many it could not print. */
static void test_burst_keeps_the_newest(void **state)
{
    (void)state;
    FILE *log = tmpfile();
    char text[8192];
    PlcRuntime *rt = start(PLC_REACT_LOG, PLC_FAIL_WARNING, 2, PLC_FAILURE_SLOTS + 4, log);
    run(rt, 3);
    PlcFailure f[PLC_FAILURE_SLOTS + 4];
    assert_int_equal(plc_client_failures(rt, f, PLC_FAILURE_SLOTS + 4), PLC_FAILURE_SLOTS);
    for (int i = 0; i < PLC_FAILURE_SLOTS; i++)
        assert_int_equal(f[i].seq, PLC_FAILURE_SLOTS + 4 - i);
    plc_test_read_log(log, text, sizeof text);
    assert_non_null(strstr(text, "task class #1 raised 4 failure(s) faster than they could be printed"));
    assert_int_equal(rt->ctx[0].failures.lost, 4);
    rt->log_file = NULL;
    plc_runtime_destroy(rt);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    PlcRuntime *rt = start(PLC_REACT_LOG, PLC_FAIL_WARNING, 0, 0, NULL);
    PlcFailure f;
    assert_int_equal(plc_fail(NULL, PLC_FAIL_ERROR, 1, "x"), PLC_ERR_ARG);
    assert_int_equal(plc_fail(&rt->ctx[0], (PlcSeverity)7, 1, "x"), PLC_ERR_ARG);
    assert_int_equal(plc_fail(&rt->ext, PLC_FAIL_ERROR, 1, "x"), PLC_ERR_ARG); /* not cyclic */
    assert_int_equal(plc_failures_latest(NULL, &f, 1), PLC_ERR_ARG);
    assert_int_equal(plc_failures_latest(&rt->ctx[0], &f, 1), 0);
    assert_false(rt->service_mode);
    plc_runtime_destroy(rt);
}

/* Real time: the class thread raises a fatal failure; the supervisor, woken, calls the
 * safe-stop hook and the classes stop. */
static void test_fatal_in_real_time_enters_service_mode(void **state)
{
    (void)state;
    PlcRuntime *rt = start(PLC_REACT_LOG, PLC_FAIL_FATAL, 5, 1, NULL);
    PlcRunLimits lim = {1000, 0, NULL}; /* ends at service mode: class #1 will not cycle again */
    PlcRtReport rep;
    plc_rt_lock();
    rt->emulated = 0;
    rt->cfg.reaction = PLC_REACT_LOG; /* a host stall of the VM must not be the service mode seen */
    assert_int_equal(plc_rt_run(rt, &lim, NULL, &rep), 0);
    assert_true(rt->service_mode);
    assert_int_equal(safe_stops, 1);
    assert_int_equal(main_cycles, 5);             /* no cycle after the failing one */
    assert_int_equal(seen_n, 1);
    assert_true(rt->prof[0].cycles < 1000);
    plc_runtime_destroy(rt);
}

/* Main1 without a home pose: the same failure and the same log line on every cycle. */
static void every_cycle(PlcContext *ctx, void *u)
{
    (void)u;
    plc_fail(ctx, PLC_FAIL_ERROR, 1, "Main1: the parameter set in force has no home pose");
    plc_log(ctx, PLC_LOG_WARN, "no home pose");
}

/* Count of lines of text holding needle; *sum: the sum of the numbers before " more time(s)". */
static int lines_with(const char *text, const char *needle, unsigned long long *sum)
{
    int n = 0;
    *sum = 0;
    for (const char *l = text; l && *l;) {
        const char *nl = strchr(l, '\n');
        size_t len = nl ? (size_t)(nl - l) : strlen(l);
        char line[512];
        snprintf(line, sizeof line, "%.*s", (int)(len < sizeof line ? len : sizeof line - 1), l);
        if (strstr(line, needle)) {
            n++;
            const char *a = strstr(line, " more time(s)");
            while (a && a > line && a[-1] >= '0' && a[-1] <= '9')
                a--;
            if (a)
                *sum += strtoull(a, NULL, 10);
        }
        l = nl ? nl + 1 : NULL;
    }
    return n;
}

/* A failure (and a log line) raised on every 0.4 ms cycle for 2 s, 5,000 times: printed 3
 * times, then one line a second with the count of the copies not printed, and the rest's
 * count at the end: 3 + 2 lines of each (5,000 lines used to come out). The counts add up:
 * 3 printed + the hidden = 5,000 copies, none lost without a word. */
/* "Main1" with this cyclic function alone in class #1 (0.4 ms), failures logged, run 5,000
 * cycles (2 s): what the runtime printed, into text. */
static void log_of_2_s(PlcCyclicFn cyclic, char *text, size_t len)
{
    char err[PLC_ERR_MAX + 128];
    plc_registry_clear();
    PlcProgram m = {"Main1", NULL, cyclic, NULL, NULL};
    assert_int_equal(plc_register_program(&m), PLC_OK);
    PlcRuntime *rt = plc_test_create(&cfg, "[system]\ncost_model = fixed\ncost = 50 us\n"
                                          "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
                                          "programs = Main1\n", 1, 0);
    rt->cfg.failure_reaction = PLC_REACT_LOG;
    FILE *log = tmpfile();
    rt->log_file = log;
    if (plc_runtime_init(rt, err, sizeof err) != 0)
        fail_msg("init: %s", err);
    run(rt, 5000);
    rt->log_file = log;
    plc_runtime_exit(rt);
    plc_test_read_log(log, text, len);
    rt->log_file = NULL;
    plc_runtime_destroy(rt);
}

static void test_message_every_cycle_is_rate_limited(void **state)
{
    (void)state;
    static char text[1 << 16];
    log_of_2_s(every_cycle, text, sizeof text);
    unsigned long long hidden;
    int printed = lines_with(text, "FAILURE error, status 1: Main1: the parameter set", &hidden);
    int summaries = lines_with(text, "the failure \"Main1: the parameter set", &hidden);
    if (printed != PLC_REPEAT_SHOWN || summaries < 2 || summaries > 3 ||
        hidden + PLC_REPEAT_SHOWN != 5000)
        fail_msg("failure lines %d, summaries %d, hidden %llu:\n%.3000s", printed, summaries,
                 hidden, text);
    printed = lines_with(text, "WARN: no home pose", &hidden);
    summaries = lines_with(text, "the message \"no home pose\"", &hidden);
    if (printed != PLC_REPEAT_SHOWN || summaries < 2 || summaries > 3 ||
        hidden + PLC_REPEAT_SHOWN != 5000)
        fail_msg("log lines %d, summaries %d, hidden %llu:\n%.3000s", printed, summaries, hidden,
                 text);
}

/* Two messages in turn, each every other cycle (the defect a one-message memory let pass):
 * each printed 3 times, then counted, 2,500 copies each over 2 s, none lost without a word. */
static void in_turn(PlcContext *ctx, void *u)
{
    (void)u;
    plc_log(ctx, PLC_LOG_WARN, plc_cycle_count(ctx) % 2 ? "axis 1 lag" : "axis 2 lag");
}

static void test_messages_in_turn_are_rate_limited(void **state)
{
    (void)state;
    static char text[1 << 16];
    log_of_2_s(in_turn, text, sizeof text);
    const char *msg[2] = {"WARN: axis 1 lag", "WARN: axis 2 lag"};
    const char *sum[2] = {"the message \"axis 1 lag\"", "the message \"axis 2 lag\""};
    for (int k = 0; k < 2; k++) {
        unsigned long long hidden;
        int printed = lines_with(text, msg[k], &hidden);
        int summaries = lines_with(text, sum[k], &hidden);
        if (printed != PLC_REPEAT_SHOWN || summaries < 2 || summaries > 3 ||
            hidden + PLC_REPEAT_SHOWN != 2500)
            fail_msg("%s: lines %d, summaries %d, hidden %llu:\n%.3000s", msg[k], printed,
                     summaries, hidden, text);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_error_with_service_reaction_stops_safely),
        cmocka_unit_test(test_error_with_log_reaction_is_read_by_error_handling),
        cmocka_unit_test(test_severity_decides_over_the_configuration),
        cmocka_unit_test(test_burst_keeps_the_newest),
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_message_every_cycle_is_rate_limited),
        cmocka_unit_test(test_messages_in_turn_are_rate_limited),
        cmocka_unit_test(test_fatal_in_real_time_enters_service_mode),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
