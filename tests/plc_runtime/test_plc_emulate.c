/* test_plc_emulate.c -- B&R semantics on the emulated X20CP1486 timeline, asserted on
 * virtual time: init/cyclic/exit order, preemption, the consistent input/output copy,
 * tolerance, a violation on exactly the injected cycle with its reaction, cost models,
 * synthetic loads, and a byte-identical trace. */
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "plc_runtime/plc_emulate.h"
#include "plc_runtime/plc_runtime.h"
#include "tests/plc_runtime/plc_test.h"

#define US 1000LL
#define MS 1000000LL

static PlcConfig cfg;
static char err[512];

static PlcRuntime *start(const char *text, int stub)
{
    return plc_test_start(&cfg, text, 1, stub);
}

static void run_cycles(PlcRuntime *rt, uint64_t cycles)
{
    PlcRunLimits lim = {cycles, 0, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), 0);
}

/* --- order of init, cyclic and exit calls ------------------------------------------------ */

static char events[64][16];
static int nevents;
static void note(const char *what, const char *name, uint64_t cycle)
{
    if (nevents < 64)
        snprintf(events[nevents++], sizeof events[0], "%s%s%llu", what, name,
                 (unsigned long long)cycle);
}
static int rec_init(PlcContext *ctx, void *u) { (void)ctx; note("i", u, 0); return 0; }
static void rec_cyclic(PlcContext *ctx, void *u) { note("c", u, plc_cycle_count(ctx)); }
static void rec_exit(PlcContext *ctx, void *u) { (void)ctx; note("x", u, 0); }

static void reg(const char *name, PlcInitFn i, PlcCyclicFn c, PlcExitFn x, void *user)
{
    PlcProgram p = {name, i, c, x, user};
    assert_int_equal(plc_register_program(&p), PLC_OK);
}

static void test_call_order(void **state)
{
    (void)state;
    plc_registry_clear();
    nevents = 0;
    reg("C", rec_init, rec_cyclic, rec_exit, "C");
    reg("A", rec_init, rec_cyclic, rec_exit, "A");
    reg("B", rec_init, rec_cyclic, rec_exit, "B");
    PlcRuntime *rt = start("[system]\ncost_model = fixed\ncost = 10 us\n"
                           "[class 2]\ncycle = 0.8 ms\ntolerance = 0.8 ms\nprograms = C\n"
                           "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\nprograms = A, B\n", 0);
    assert_int_equal(nevents, 3); /* every init before any cycle, class order then program order */
    run_cycles(rt, 3);
    plc_runtime_exit(rt);
    static const char *const want[] = {"iA0", "iB0", "iC0", "cA1", "cB1", "cC1", "cA2", "cB2",
                                       "cA3", "cB3", "xC0", "xB0", "xA0"};
    assert_int_equal(nevents, 13);
    for (int i = 0; i < 13; i++)
        assert_string_equal(events[i], want[i]);
    assert_int_equal(rt->prof[0].cycles, 3);
    assert_int_equal(rt->elapsed_ns, 820 * US); /* cycle 3 of class 1: 0.8 ms + 2 x 10 us */
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

static int fail_init(PlcContext *ctx, void *u) { (void)ctx; (void)u; return 7; }

static void test_init_failure_stops_start(void **state)
{
    (void)state;
    plc_registry_clear();
    nevents = 0;
    reg("A", rec_init, rec_cyclic, rec_exit, "A");
    reg("B", fail_init, rec_cyclic, rec_exit, "B");
    PlcRuntime *rt = plc_test_create(&cfg, "[class 1]\ncycle = 0.4 ms\ntolerance = 0 ms\n"
                                          "programs = A, B\n", 1, 0);
    assert_int_equal(plc_runtime_init(rt, err, sizeof err), -1);
    assert_non_null(strstr(err, "init of program 'B' (class #1) failed with status 7"));
    assert_int_equal(nevents, 2);        /* A's init, then A's exit: B never initialised */
    assert_string_equal(events[1], "xA0");
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

/* --- preemption and the consistent copy ---------------------------------------------------- */

static int pv_fast, pv_slow;
static double slow_seen[16], fast_seen[4];
static int owner_rc;

static int w1_init(PlcContext *ctx, void *u)
{
    (void)u;
    pv_fast = plc_pv_declare(ctx, "fast", 0.0);
    return pv_fast >= 0 ? 0 : -1;
}
static void w1_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    uint64_t k = plc_cycle_count(ctx);
    if (k < 16)
        plc_pv_read(ctx, plc_pv_find(ctx, "slow"), &slow_seen[k]);
    plc_pv_write(ctx, pv_fast, (double)k);
}
static int w2_init(PlcContext *ctx, void *u)
{
    (void)u;
    pv_slow = plc_pv_declare(ctx, "slow", 0.0);
    return pv_slow >= 0 ? 0 : -1;
}
static void w2_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    uint64_t k = plc_cycle_count(ctx);
    if (k < 4)
        plc_pv_read(ctx, pv_fast, &fast_seen[k]);
    owner_rc = plc_pv_write(ctx, pv_fast, -1.0); /* not ours: refused */
    plc_pv_write(ctx, pv_slow, (double)k);
}

static void test_preemption_and_consistent_copy(void **state)
{
    (void)state;
    plc_registry_clear();
    reg("W1", w1_init, w1_cyclic, NULL, NULL);
    reg("W2", w2_init, w2_cyclic, NULL, NULL);
    PlcRuntime *rt = start("[system]\ncost_model = fixed\n"
                           "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\nprograms = W1\n"
                           "[class 2]\ncycle = 2 ms\ntolerance = 2 ms\nprograms = W2\n"
                           "[program W1]\ncost = 100 us\n[program W2]\ncost = 1 ms\n", 0);
    run_cycles(rt, 10);
    /* Class 2 starts at 100 us, is preempted at 0.4, 0.8, 1.2 ms by 100 us each: ends at
     * 1.4 ms; its second cycle runs 2.1 .. 3.4 ms. Class 1 is never delayed. */
    assert_int_equal(rt->prof[1].run.max_ns, 1300 * US);
    assert_int_equal(rt->prof[1].run.min_ns, 1300 * US);
    assert_int_equal(rt->prof[1].latency.max_ns, 100 * US);
    assert_int_equal(rt->prof[0].latency.max_ns, 0);
    assert_int_equal(rt->prof[1].busy_ns, 2 * MS);
    assert_int_equal(rt->prof[1].response.max_ns, 1400 * US); /* end minus release */
    assert_int_equal(rt->prof[0].response.max_ns, 100 * US);
    /* Class 2's input copy is latched at its start: class 1's output of cycle 1 (ended at
     * 100 us) and of cycle 6 (ended at 2.1 ms). */
    assert_true(fast_seen[1] == 1.0);
    assert_true(fast_seen[2] == 6.0);
    /* Class 2's output is handed over at its end (1.4 ms, 3.4 ms), not while it runs. */
    for (int k = 1; k <= 4; k++)
        assert_true(slow_seen[k] == 0.0);
    for (int k = 5; k <= 9; k++)
        assert_true(slow_seen[k] == 1.0);
    assert_true(slow_seen[10] == 2.0);
    assert_int_equal(owner_rc, PLC_ERR_OWNER);
    assert_int_equal(rt->ctx[1].owner_errors, 2);  /* counted for the profile */
    double v = 0;
    assert_int_equal(plc_client_read_lreal(rt, pv_fast, &v), PLC_OK);
    assert_true(v == 10.0);
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

/* --- tolerance ---------------------------------------------------------------------------- */

static int64_t seen_release[8];
static void t_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    if (plc_cycle_count(ctx) < 8)
        seen_release[plc_cycle_count(ctx)] = plc_cycle_start_ns(ctx);
}

static const char *TOL_CFG = "[system]\ntick = 1 ms\ncost_model = fixed\nreaction = log\n"
                             "[class 1]\ncycle = 1 ms\ntolerance = 0.4 ms\nprograms = T\n"
                             "[program T]\ncost = 100 us\n"
                             "[fault]\nprogram = T\ncycles = 3\nextra = ";

static void test_tolerance_delays_next_start(void **state)
{
    (void)state;
    plc_registry_clear();
    reg("T", NULL, t_cyclic, NULL, NULL);
    char text[512];
    /* Cycle 3 runs 1.3 ms: over its cycle time but within cycle + tolerance (1.4 ms). */
    snprintf(text, sizeof text, "%s1200 us\n", TOL_CFG);
    PlcRuntime *rt = start(text, 0);
    run_cycles(rt, 6);
    assert_int_equal(rt->violations, 0);
    /* The next start is delayed to the end of cycle 3 (3.3 ms): 300 us late; then on grid. */
    assert_int_equal(rt->prof[0].latency.max_ns, 300 * US);
    assert_int_equal(rt->prof[0].hist[300], 1);
    assert_int_equal(rt->prof[0].hist[0], 5);
    assert_int_equal(seen_release[4], 3 * MS); /* the program sees the nominal start */
    plc_runtime_destroy(rt);

    /* 1.5 ms: still running at release + 1.4 ms = 3.4 ms: a violation, detected then. */
    snprintf(text, sizeof text, "%s1400 us\n", TOL_CFG);
    rt = start(text, 0);
    run_cycles(rt, 6);
    assert_int_equal(rt->violations, 1);
    assert_int_equal(rt->viol[0].cycle, 3);
    assert_int_equal(rt->viol[0].detected_ns, 3400 * US);
    assert_int_equal(rt->viol[0].deadline_ns, 3400 * US);
    assert_int_equal(rt->prof[0].cycles, 6); /* reaction "log": the class goes on */
    plc_runtime_destroy(rt);

    /* Exactly at cycle + tolerance is not "still running". */
    snprintf(text, sizeof text, "%s1300 us\n", TOL_CFG);
    rt = start(text, 0);
    run_cycles(rt, 6);
    assert_int_equal(rt->violations, 0);
    plc_runtime_destroy(rt);

    /* 2.6 ms: cycle 3 runs 2.0 .. 4.6 ms, past its own deadline (3.4 ms) and past that of
     * cycle 4 (released 3 ms, deadline 4.4 ms), which has not started then: two violations,
     * each at its deadline. Cycle 4 then runs 4.6 .. 4.7 ms, cycle 5 4.7 .. 4.8 ms (deadline
     * 5.4 ms): no more. */
    snprintf(text, sizeof text, "%s2500 us\n", TOL_CFG);
    rt = start(text, 0);
    FILE *log = tmpfile();
    rt->log_file = log;
    run_cycles(rt, 6);
    char logged[4096];
    plc_test_read_log(log, logged, sizeof logged);
    assert_non_null(strstr(logged, "cycle 4, not started by its deadline; release 3.000000 ms, "
                                   "start -, deadline 4.400000 ms, detected 4.400000 ms"));
    assert_int_equal(rt->violations, 2);
    assert_int_equal(rt->viol[0].cycle, 3);
    assert_string_equal(cfg.program[rt->viol[0].program].name, "T");
    assert_int_equal(rt->viol[0].detected_ns, 3400 * US);
    assert_int_equal(rt->viol[1].cycle, 4);
    assert_int_equal(rt->viol[1].program, PLC_PROG_NOT_STARTED);
    assert_int_equal(rt->viol[1].release_ns, 3 * MS);
    assert_int_equal(rt->viol[1].start_ns, -1);
    assert_int_equal(rt->viol[1].detected_ns, 4400 * US);
    assert_int_equal(rt->prof[0].latency.max_ns, 1600 * US); /* cycle 4: 4.6 - 3.0 ms */
    assert_int_equal(rt->prof[0].cycles, 6);                 /* none skipped */
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

/* --- violation on exactly the injected cycle, and the service-mode reaction ------------- */

static int safe_stops, eh_cycles, pv_hmi;
static void safe_stop(void *u) { (void)u; safe_stops++; }
static int eh_init(PlcContext *ctx, void *u)
{
    (void)u;
    return plc_register_safe_stop(ctx, safe_stop, NULL);
}
static void eh_cyclic(PlcContext *ctx, void *u) { (void)ctx; (void)u; eh_cycles++; }

static PlcRuntime *figure81_with_fault(PlcReaction reaction, FILE *log)
{
    plc_registry_clear();
    reg("ErrorHandling", eh_init, eh_cyclic, NULL, NULL);
    safe_stops = eh_cycles = 0;
    ParseError perr;
    assert_int_equal(plc_config_parse_file(&cfg, "tasks/tasks.cfg", &perr), 0); /* Figure 8.1 */
    /* Its classes and programs, not its fieldbus: this runtime test links no I/O driver. */
    memset(&cfg.io, 0, sizeof cfg.io);
    cfg.nservices = 0; /* nor its command console */
    /* Nor its measured costs (tasks/costs.cfg): every program at the 10 us default. */
    for (int i = 0; i < cfg.nprograms; i++)
        cfg.program[i].instructions = -1;
    cfg.reaction = reaction;
    /* Class #1 costs 8 x 10 us; +800 us on cycle 1000 ends it 880 us after its release,
     * past cycle + tolerance (800 us). */
    assert_int_equal(plc_config_add_fault(&cfg, "Main1:800:1000", err, sizeof err), 0);
    PlcRuntime *rt = plc_runtime_create_ex(&cfg, 1, 1, err, sizeof err);
    assert_non_null(rt);
    rt->log_file = log;
    pv_hmi = plc_client_declare_lreal(rt, "hmi.command", 0.0); /* an interface */
    assert_true(pv_hmi >= 0);
    assert_int_equal(plc_runtime_init(rt, err, sizeof err), 0);
    return rt;
}

static void test_violation_on_injected_cycle_log(void **state)
{
    (void)state;
    PlcRuntime *rt = figure81_with_fault(PLC_REACT_LOG, NULL);
    run_cycles(rt, 2500);
    assert_int_equal(rt->violations, 1);
    assert_int_equal(rt->prof[0].violations, 1);
    const PlcViolation *v = &rt->viol[0];
    assert_int_equal(v->class_index, 0);
    assert_int_equal(v->cycle, 1000);
    assert_string_equal(cfg.program[v->program].name, "Main1");
    assert_int_equal(v->release_ns, 999 * 400 * US);
    assert_int_equal(v->detected_ns, 999 * 400 * US + 800 * US);
    assert_int_equal(rt->prof[0].cycles, 2500);
    assert_int_equal(safe_stops, 0);
    assert_false(rt->service_mode);
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

static void test_violation_service_mode(void **state)
{
    (void)state;
    FILE *log = tmpfile();
    PlcRuntime *rt = figure81_with_fault(PLC_REACT_SERVICE, log);
    run_cycles(rt, 2500);
    assert_int_equal(rt->violations, 1);
    assert_int_equal(rt->viol[0].cycle, 1000);
    assert_true(rt->service_mode);
    assert_int_equal(safe_stops, 1);         /* the application's hook stopped the axes */
    assert_int_equal(eh_cycles, 1000);       /* no class ran after the violation */
    assert_int_equal(rt->prof[0].cycles, 999);
    assert_int_equal(rt->elapsed_ns, 999 * 400 * US + 800 * US);
    assert_int_equal(rt->service_ns, 999 * 400 * US + 800 * US); /* hooks at the deadline */
    /* The process keeps its interfaces: external variables still written and read. */
    double v = 0;
    assert_int_equal(plc_client_write_lreal(rt, pv_hmi, 3.0), PLC_OK);
    assert_int_equal(plc_client_read_lreal(rt, pv_hmi, &v), PLC_OK);
    assert_true(v == 3.0);
    plc_runtime_exit(rt);                    /* the process and its exit path stay usable */
    char text[2048];
    plc_test_read_log(log, text, sizeof text);
    assert_non_null(strstr(text, "CYCLE-TIME VIOLATION: task class #1 (cycle 0.4 ms, tolerance "
                                 "0.4 ms) cycle 1000, program Main1 running"));
    assert_non_null(strstr(text, "release 399.600000 ms"));
    assert_non_null(strstr(text, "deadline 400.400000 ms"));
    assert_non_null(strstr(text, "SERVICE MODE"));
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

/* --- cost models ------------------------------------------------------------------------ */

static void reporter(PlcContext *ctx, void *u)
{
    (void)u;
    plc_report_cost_ns(ctx, 123456);
}
static void counter(PlcContext *ctx, void *u)
{
    (void)u;
    plc_report_instructions(ctx, 1000);
}

static void test_cost_models(void **state)
{
    (void)state;
    plc_registry_clear();
    reg("R", NULL, reporter, NULL, NULL);
    reg("I", NULL, counter, NULL, NULL);
    reg("F", NULL, NULL, NULL, NULL);
    const char *body = "[class 1]\ncycle = 1 ms\ntolerance = 1 ms\nprograms = R, I, F\n"
                       "[program F]\ncost = 42 us\n";
    char text[512];
    snprintf(text, sizeof text, "[system]\ntick = 1 ms\ncost_model = reported\nns_per_instruction = 2.5\n%s", body);
    PlcRuntime *rt = start(text, 0);
    run_cycles(rt, 4);
    int r = plc_config_find_program(&cfg, "R"), i = plc_config_find_program(&cfg, "I"),
        f = plc_config_find_program(&cfg, "F");
    assert_int_equal(rt->prog[r].run.max_ns, 123456);
    assert_int_equal(rt->prog[i].run.max_ns, 2500);
    assert_int_equal(rt->prog[f].run.max_ns, 42 * US);
    assert_int_equal(rt->prof[0].busy_ns, 4 * (123456 + 2500 + 42000));
    plc_runtime_destroy(rt);

    snprintf(text, sizeof text, "[system]\ntick = 1 ms\ncost_model = fixed\ncost = 5 us\n%s", body);
    rt = start(text, 0);
    run_cycles(rt, 4);
    assert_int_equal(rt->prog[r].run.max_ns, 5 * US); /* reports ignored */
    assert_int_equal(rt->prog[f].run.max_ns, 42 * US);
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

static void spin_200us(PlcContext *ctx, void *u)
{
    (void)ctx;
    (void)u;
    plc_burn_cpu_ns(200 * US);
}

static void test_measured_cost_model(void **state)
{
    (void)state;
    plc_registry_clear();
    reg("Spin", NULL, spin_200us, NULL, NULL);
    PlcRuntime *rt = start("[system]\ntick = 1 ms\ncost_model = measured\ncpu_factor = 3\n"
                           "[class 1]\ncycle = 10 ms\ntolerance = 10 ms\nprograms = Spin\n", 0);
    struct timespec w0, w1;
    clock_gettime(CLOCK_MONOTONIC, &w0);
    run_cycles(rt, 5);
    clock_gettime(CLOCK_MONOTONIC, &w1);
    int64_t wall_ns = (int64_t)(w1.tv_sec - w0.tv_sec) * 1000000000LL + (w1.tv_nsec - w0.tv_nsec);
    /* Cost = host time x 3. Host time is at least the 200 us of CPU burnt, and the five runs
     * together at most the wall time of the whole emulation: both bounds hold on any host
     * load, and the upper one fails for a factor much above 3 (the default 15, say). */
    int sp = plc_config_find_program(&cfg, "Spin");
    assert_int_equal(rt->prog[sp].net.n, 5);
    assert_true(rt->prog[sp].net.min_ns >= 600 * US);
    assert_true(rt->prog[sp].net.sum_ns <= 3 * wall_ns);
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

/* --- synthetic load ----------------------------------------------------------------------- */

static void test_load_program(void **state)
{
    (void)state;
    PlcLoadSpec spec = {1, 100 * US, 20 * US, 500 * US, 10, 7};
    PlcLoadState st;
    PlcProgram p;
    plc_load_program(&p, &st, "L", &spec);
    int64_t lo = INT64_MAX, hi = 0;
    for (uint64_t k = 1; k <= 100; k++) {
        int64_t c = plc_load_cycle_cost_ns(&st, k);
        assert_true(c >= 100 * US);
        if (k % 10 == 0) {
            assert_true(c >= 600 * US && c <= 620 * US);
        } else {
            assert_true(c <= 120 * US);
            lo = c < lo ? c : lo;
            hi = c > hi ? c : hi;
        }
    }
    /* The jitter is drawn: 90 uniform draws over 0..20 us span most of it (seeded, so exact). */
    assert_true(hi - lo > 10 * US);
    plc_registry_clear();
    PlcRuntime *rt = start("[system]\ntick = 1 ms\nreaction = log\n"
                           "[class 1]\ncycle = 1 ms\ntolerance = 0 ms\nprograms = L\n"
                           "[program L]\nbusy = 100 us\njitter = 20 us\nspike = 950 us\n"
                           "spike_every = 10\n", 0);
    run_cycles(rt, 100);
    /* Every 10th cycle lasts >= 1.05 ms > cycle + tolerance: ten violations, on cycles 10k. */
    assert_int_equal(rt->violations, 10);
    for (int k = 0; k < 10; k++)
        assert_int_equal(rt->viol[k].cycle, 10 * (k + 1));
    plc_runtime_destroy(rt);
}

/* --- determinism of the trace -------------------------------------------------------------- */

static size_t run_to_trace(const char *path, char *buf, size_t len)
{
    PlcConfig c;
    assert_int_equal(plc_config_parse_file(&c, "plc_runtime/examples/load.cfg", NULL), 0);
    assert_int_equal(plc_config_add_fault(&c, "Motion:900:50", err, sizeof err), 0);
    c.reaction = PLC_REACT_LOG;
    PlcRuntime *rt = plc_runtime_create(&c, 1, err, sizeof err);
    assert_non_null(rt);
    rt->log_file = NULL;
    assert_int_equal(plc_runtime_init(rt, err, sizeof err), 0);
    PlcTrace t;
    assert_int_equal(plc_trace_open(&t, path, &c, "emulated x20cp1486", 0, err, sizeof err), 0);
    PlcRunLimits lim = {0, 200 * MS, NULL};
    plc_emulate_run(rt, &lim, &t);
    assert_int_equal(plc_trace_close(&t, err, sizeof err), 0);
    assert_true(rt->violations >= 1);
    plc_runtime_destroy(rt);
    FILE *f = fopen(path, "rb");
    size_t n = fread(buf, 1, len, f);
    fclose(f);
    remove(path);
    return n;
}

static void test_trace_is_byte_identical(void **state)
{
    (void)state;
    plc_registry_clear();
    static char a[1 << 22], b[1 << 22];
    size_t na = run_to_trace("/tmp/plc_trace_a.json", a, sizeof a);
    size_t nb = run_to_trace("/tmp/plc_trace_b.json", b, sizeof b);
    assert_true(na > 1000 && na < sizeof a);
    assert_int_equal(na, nb);
    assert_memory_equal(a, b, na);
    a[na] = '\0';
    assert_non_null(strstr(a, "\"traceEvents\""));
    assert_non_null(strstr(a, "\"name\":\"cycle-time violation\""));

    /* The same timeline as a Value Change Dump: byte-identical too, with the violation pulse
     * of class #1 (variable '#') at release 49 x 0.4 ms + 0.8 ms = 20.4 ms. */
    na = run_to_trace("/tmp/plc_trace_a.vcd", a, sizeof a);
    nb = run_to_trace("/tmp/plc_trace_b.vcd", b, sizeof b);
    assert_true(na > 1000 && na < sizeof a);
    assert_int_equal(na, nb);
    assert_memory_equal(a, b, na);
    a[na] = '\0';
    assert_non_null(strstr(a, "$enddefinitions $end"));
    assert_non_null(strstr(a, "\n#20400000\n1#\n#20400001\n0#\n"));
}

/* --- the program logger and non-cyclic variables ------------------------------------------- */

static int pv_ext;
static double ext_seen[4];
static void logger_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    uint64_t k = plc_cycle_count(ctx);
    if (k < 4)
        plc_pv_read(ctx, pv_ext, &ext_seen[k]);
    plc_log(ctx, PLC_LOG_WARN, "cycle %llu of class %d", (unsigned long long)k, plc_task_class(ctx));
}

static void test_logger_and_external_variables(void **state)
{
    (void)state;
    plc_registry_clear();
    reg("Logger", NULL, logger_cyclic, NULL, NULL);
    PlcRuntime *rt = plc_test_create(&cfg, "[system]\ncost_model = fixed\ncost = 5 us\n"
                                          "[class 1]\ncycle = 0.4 ms\ntolerance = 0 ms\n"
                                          "programs = AxesIO, Logger\n"
                                          "[program AxesIO]\nbusy = 20 us\n", 1, 0);
    FILE *log = tmpfile();
    rt->log_file = log;
    pv_ext = plc_client_declare_lreal(rt, "drive.position", 1.25);
    assert_true(pv_ext >= 0);
    assert_int_equal(plc_runtime_init(rt, err, sizeof err), 0);
    assert_int_equal(plc_client_declare_lreal(rt, "late", 0.0), PLC_ERR_STATE);
    double v = 0;
    assert_int_equal(plc_client_read_lreal(rt, pv_ext, &v), PLC_OK);
    assert_true(v == 1.25);
    assert_int_equal(plc_client_write_lreal(rt, pv_ext, 2.5), PLC_OK);
    run_cycles(rt, 3);
    assert_true(ext_seen[1] == 2.5);  /* latched at the class's next cycle start */
    assert_true(ext_seen[2] == 2.5);
    char text[2048];
    plc_test_read_log(log, text, sizeof text);
    /* Virtual time stamp: the Logger runs after AxesIO's 20 us in cycle 2 (release 0.4 ms). */
    assert_non_null(strstr(text, "[     0.000420 s] #1 Logger WARN: cycle 2 of class 1"));
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

/* --- the stop flag (Ctrl-C / SIGTERM) ends an emulated run that has no limit ------------- */

static void test_stop_flag_ends_emulation(void **state)
{
    (void)state;
    plc_registry_clear();
    PlcRuntime *rt = start("[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\nprograms = Idle\n", 1);
    volatile sig_atomic_t flag = 1;
    PlcRunLimits lim = {0, 0, &flag};  /* no cycle or time limit */
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), 0);
    /* Polled every 65536 scheduler steps: ended after them, far short of any horizon. */
    assert_true(rt->prof[0].cycles > 0);
    assert_true(rt->elapsed_ns < 60LL * 1000 * MS);
    plc_runtime_destroy(rt);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_call_order),
        cmocka_unit_test(test_init_failure_stops_start),
        cmocka_unit_test(test_preemption_and_consistent_copy),
        cmocka_unit_test(test_tolerance_delays_next_start),
        cmocka_unit_test(test_violation_on_injected_cycle_log),
        cmocka_unit_test(test_violation_service_mode),
        cmocka_unit_test(test_cost_models),
        cmocka_unit_test(test_measured_cost_model),
        cmocka_unit_test(test_load_program),
        cmocka_unit_test(test_trace_is_byte_identical),
        cmocka_unit_test(test_logger_and_external_variables),
        cmocka_unit_test(test_stop_flag_ends_emulation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
