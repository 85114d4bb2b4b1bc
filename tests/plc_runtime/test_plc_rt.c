/* test_plc_rt.c -- real-time mode (SCHED_FIFO threads when permitted, ordinary threads
 * otherwise): cycle order and counts, and a program that overruns on purpose by far more
 * than any scheduling noise, detected on its cycle and answered by the reaction. */
#define _GNU_SOURCE /* flock (plc_rt_lock.h), sched_getcpu, CPU_SET */
#include <pthread.h>
#include <sched.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <linux/capability.h>

#include <cmocka.h>

#include "plc_runtime/plc_client.h"
#include "plc_runtime/plc_iodriver.h"
#include "plc_runtime/plc_rt.h"
#include "tests/plc_runtime/plc_rt_lock.h"
#include "plc_runtime/plc_runtime.h"
#include "tests/plc_runtime/plc_test.h"

#define MS 1000000LL

static PlcConfig cfg;

static char order[256];
static size_t norder;
static int rec_init(PlcContext *ctx, void *u)
{
    (void)ctx;
    if (norder < sizeof order - 1)
        order[norder++] = (char)(*(const char *)u + 32); /* lower case: init */
    return 0;
}
/* Where and how each class's thread ran: CPU, policy, priority (last cycle seen). */
static int seen_cpu[2], seen_policy[2], seen_prio[2];
static void rec_cyclic(PlcContext *ctx, void *u)
{
    (void)ctx;
    if (plc_task_class(ctx) == 1 && norder < sizeof order - 1)
        order[norder++] = *(const char *)u;
}
static void where_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    int c = plc_task_class(ctx) - 1;
    struct sched_param sp;
    seen_cpu[c] = sched_getcpu();
    pthread_getschedparam(pthread_self(), &seen_policy[c], &sp);
    seen_prio[c] = sp.sched_priority;
}

static int safe_stops;
static void safe_stop(void *u) { (void)u; safe_stops++; }
static int o_init(PlcContext *ctx, void *u)
{
    (void)u;
    return plc_register_safe_stop(ctx, safe_stop, NULL);
}

static PlcRuntime *start(const char *text)
{
    return plc_test_start(&cfg, text, 0, 0);
}

static void test_rt_cycles_in_order(void **state)
{
    (void)state;
    plc_registry_clear();
    norder = 0;
    PlcProgram a = {"A", rec_init, rec_cyclic, NULL, "A"}, b = {"B", rec_init, rec_cyclic, NULL, "B"};
    PlcProgram w1 = {"W1", NULL, where_cyclic, NULL, NULL}, w2 = {"W2", NULL, where_cyclic, NULL, NULL};
    assert_int_equal(plc_register_program(&a), 0);
    assert_int_equal(plc_register_program(&b), 0);
    assert_int_equal(plc_register_program(&w1), 0);
    assert_int_equal(plc_register_program(&w2), 0);
    /* reaction = log: a host stall of more than 2 ms (seen under TSan on a loaded machine)
     * must not put the run into service mode and end it early; order and placement are
     * what this test checks, the cycle-time supervision has tests of its own below. */
    PlcRuntime *rt = start("[system]\ntick = 1 ms\nreaction = log\n"
                           "[class 1]\ncycle = 2 ms\ntolerance = 2 ms\nprograms = A, B, W1\n"
                           "[class 2]\ncycle = 4 ms\ntolerance = 4 ms\nprograms = W2\n");
    cpu_set_t before, after;
    assert_int_equal(sched_getaffinity(0, sizeof before, &before), 0);
    seen_cpu[0] = seen_cpu[1] = -1;
    PlcRunLimits lim = {20, 0, NULL};
    PlcRtReport rep;
    assert_int_equal(plc_rt_run(rt, &lim, NULL, &rep), 0);
    /* The defaults: SCHED_FIFO in class order (90, 89) and every class on CPU 1 (on a
     * machine that has one), and the caller's own affinity given back afterwards. */
    if (rep.realtime) {
        assert_int_equal(seen_policy[0], SCHED_FIFO);
        assert_int_equal(seen_policy[1], SCHED_FIFO);
        assert_int_equal(seen_prio[0], 90);
        assert_int_equal(seen_prio[1], 89);
    }
    if (sysconf(_SC_NPROCESSORS_ONLN) >= 2) {
        assert_int_equal(seen_cpu[0], 1);
        assert_int_equal(seen_cpu[1], 1);
    }
    assert_int_equal(sched_getaffinity(0, sizeof after, &after), 0);
    assert_true(CPU_EQUAL(&before, &after));
    print_message("real-time mode: %s; %s\n", rep.realtime ? "SCHED_FIFO" : "ordinary threads",
                  rep.note);
    order[norder] = '\0';
    assert_int_equal(rt->prof[0].cycles, 20);
    assert_int_equal(strncmp(order, "abABABABAB", 10), 0);
    for (size_t i = 2; i < norder; i++)
        assert_int_equal(order[i], (i % 2) ? 'B' : 'A');
    assert_true(rt->prof[1].cycles >= 5);      /* class #2 ran alongside (10 releases) */
    assert_true(rt->elapsed_ns >= 38 * MS);   /* 20 cycles of 2 ms: the clock was honoured */
    /* The latency histogram holds one start per cycle (bins + overflow). */
    uint64_t binned = rt->prof[0].hist_overflow;
    for (int i = 0; i < PLC_HIST_BINS; i++)
        binned += rt->prof[0].hist[i];
    assert_int_equal(binned, 20);
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

/* Cycle 3 of class #1 (cycle = tolerance = 40 ms) runs 240 ms more, against a budget of
 * 80 ms: the budget is above the host stalls of a loaded VM (seen up to ~75 ms, rarely more),
 * so no other cycle is late, and the overrun is far beyond them, so it is neither missed nor
 * faked. (A 20 ms budget, as before, let a host stall make cycle 1 the first violation.)
 * The program overruns on purpose by blocking (service mode), or a [fault] burns the CPU
 * (log), or the program burns it (a class kept off the CPU). The CPU burns stay well under
 * the kernel's SCHED_FIFO allowance (950 ms per second), which would stall the next tests. */
#define CYCLE_MS 40LL
#define BURN_MS 240LL
static const char *OVERRUN = "[system]\ntick = 1 ms\nreaction = %s\n"
                             "[class 1]\ncycle = 40 ms\ntolerance = 40 ms\nprograms = O\n%s";
static const char *OVERRUN_FAULT = "[fault]\nprogram = O\nextra = 240 ms\ncycles = 3\n";

static int exits;
static void o_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    if (plc_cycle_count(ctx) == 3)
        plc_burn_cpu_ns(BURN_MS * MS);
}
static void o_blocking_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    struct timespec ts = {0, BURN_MS * MS};
    if (plc_cycle_count(ctx) == 3)
        nanosleep(&ts, NULL); /* the overrun on purpose: blocking is what cyclic code must not */
}
static void o_exit(PlcContext *ctx, void *u) { (void)ctx; (void)u; exits++; }

static PlcRuntime *start_overrun(const char *reaction, int by_fault)
{
    plc_registry_clear();
    safe_stops = exits = 0;
    PlcProgram o = {"O", o_init, by_fault ? NULL : o_blocking_cyclic, o_exit, NULL};
    assert_int_equal(plc_register_program(&o), 0);
    char text[512];
    snprintf(text, sizeof text, OVERRUN, reaction, by_fault ? OVERRUN_FAULT : "");
    return start(text);
}

/* A host stall longer than the 80 ms budget before cycle 3 (rare; seen only with another
 * real-time run on the machine) makes an earlier cycle the first violation. Such a run says
 * nothing about the planned overrun, so it is repeated, at most RT_ATTEMPTS times in all;
 * the planned one is still asserted exactly. */
#define RT_ATTEMPTS 3
static PlcRuntime *run_overrun(const char *reaction, int by_fault, const PlcRunLimits *lim)
{
    for (int attempt = 1;; attempt++) {
        PlcRuntime *rt = start_overrun(reaction, by_fault);
        PlcRtReport rep;
        assert_int_equal(plc_rt_run(rt, lim, NULL, &rep), 0);
        if (rt->violations == 0 || rt->viol[0].cycle >= 3 || attempt == RT_ATTEMPTS)
            return rt;
        print_message("host stall: first violation on cycle %llu, before the planned one; again\n",
                      (unsigned long long)rt->viol[0].cycle);
        plc_runtime_destroy(rt);
    }
}

static void test_rt_overrun_service_mode(void **state)
{
    (void)state;
    PlcRunLimits lim = {10, 3000 * MS, NULL};
    PlcRuntime *rt = run_overrun("service", 0, &lim);
    assert_true(rt->violations >= 1);
    const PlcViolation *v = &rt->viol[0];
    assert_int_equal(v->class_index, 0);
    assert_int_equal(v->cycle, 3);
    assert_string_equal(cfg.program[v->program].name, "O");
    assert_int_equal(v->release_ns, 2 * CYCLE_MS * MS);
    assert_int_equal(v->deadline_ns, 4 * CYCLE_MS * MS);
    assert_true(v->detected_ns >= v->deadline_ns);
    /* Caught while still running (the watchdog), long before the burn ends. */
    assert_true(v->detected_ns < v->release_ns + BURN_MS * MS);
    assert_true(rt->service_mode);
    assert_int_equal(safe_stops, 1);
    assert_true(rt->service_ns >= v->detected_ns);
    print_message("violation detected %.3f ms after the deadline, safe-stop hook %.3f ms later\n",
                  (double)(v->detected_ns - v->deadline_ns) / 1e6,
                  (double)(rt->service_ns - v->detected_ns) / 1e6);
    assert_true(rt->prof[0].cycles <= 3); /* no cycle after the violating one */
    plc_runtime_exit(rt);
    assert_int_equal(exits, 1);           /* shutdown after service mode still runs exit */
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

static void test_rt_overrun_log_only(void **state)
{
    (void)state;
    PlcRunLimits lim = {10, 0, NULL};
    PlcRuntime *rt = run_overrun("log", 1, &lim);
    assert_true(rt->violations >= 1);
    assert_int_equal(rt->viol[0].cycle, 3);
    assert_string_equal(cfg.program[rt->viol[0].program].name, "O");
    assert_true(rt->viol[0].detected_ns < rt->viol[0].release_ns + BURN_MS * MS);
    assert_false(rt->service_mode);
    assert_int_equal(safe_stops, 0);
    assert_int_equal(rt->prof[0].cycles, 10);  /* the class went on */
    /* The overrun delayed the starts after it: cycle 4 (release 3 cycles) cannot start before
     * cycle 3 (release 2 cycles) has burnt its 240 ms of CPU time. */
    assert_true(rt->prof[0].latency.max_ns >= (BURN_MS - CYCLE_MS) * MS);
    assert_true(rt->prof[0].hist_overflow >= 1);
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

/* Leaving service mode in real time: run 3 of class #1 (cycle = tolerance = 40 ms, the
 * 80 ms budget of the overrun tests above) blocks 240 ms and puts the runtime into service
 * mode; a client thread resets it while that cycle still blocks; the class resumes on its
 * grid (cycle numbers on, no cycle released before the reset, the cycles not run no
 * violations), the I/O driver sees service mode come and go, and the 3rd cycle after the
 * resume overruns again: a second violation, service mode again, the safe-stop hook called
 * again (armed by the reset). A host stall past 80 ms would add a violation: repeated. */
#define RS_MAX 64
static struct {
    uint64_t cyc[RS_MAX];       /* cycle numbers of the runs, in order */
    volatile int n;             /* runs so far */
    int seen[8], nseen;         /* plc_io_service_mode as the bus saw it, on each change */
    int reset_rc, reset_again_rc;
    int64_t reset_ns;           /* runtime time when the reset returned */
    int runs_at_reset;
} RS;

static void rs_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    int n = RS.n;
    if (n < RS_MAX)
        RS.cyc[n] = plc_cycle_count(ctx);
    __atomic_store_n(&RS.n, n + 1, __ATOMIC_RELEASE);
    struct timespec ts = {0, BURN_MS * MS};
    if (n + 1 == 3 || n + 1 == 6)
        nanosleep(&ts, NULL); /* the overruns on purpose */
}

static int rs_drv_init(PlcIoSetup *io, const char *const *options, void *user)
{
    (void)options;
    (void)user;
    return plc_io_declare_input(io, "rs.in", &plc_type_lreal, "") >= 0 ? 0 : -1;
}

static void rs_drv_cycle(PlcIoBus *bus, int64_t t_ns, void *user)
{
    (void)t_ns;
    (void)user;
    int sm = plc_io_service_mode(bus);
    if (RS.nseen < 8 && (RS.nseen == 0 || RS.seen[RS.nseen - 1] != sm))
        RS.seen[RS.nseen++] = sm;
}

/* The client: waits for service mode, lets 100 ms pass (2.5 bus cycles: the driver sees it,
 * and run 3 still blocks), then resets (twice: the second finds none). */
static void *rs_client(void *arg)
{
    PlcRuntime *rt = arg;
    const struct timespec poll = {0, 1000000L}, pause = {0, 100 * MS};
    for (int i = 0; i < 3000 && !plc_client_service_mode(rt); i++)
        nanosleep(&poll, NULL);
    nanosleep(&pause, NULL);
    RS.reset_rc = plc_client_service_reset(rt);
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    RS.reset_ns = (int64_t)now.tv_sec * 1000000000LL + now.tv_nsec -
                  __atomic_load_n(&rt->epoch_ns, __ATOMIC_RELAXED);
    RS.runs_at_reset = __atomic_load_n(&RS.n, __ATOMIC_ACQUIRE);
    RS.reset_again_rc = plc_client_service_reset(rt);
    return NULL;
}

static PlcRuntime *run_reset_once(void)
{
    plc_registry_clear();
    plc_io_registry_clear();
    safe_stops = 0;
    memset(&RS, 0, sizeof RS);
    PlcProgram o = {"O", o_init, rs_cyclic, NULL, NULL};
    PlcIoDriver d = {"rs", rs_drv_init, rs_drv_cycle, NULL, NULL};
    assert_int_equal(plc_register_program(&o), 0);
    assert_int_equal(plc_io_register_driver(&d), 0);
    PlcRuntime *rt = start("[system]\ntick = 1 ms\nreaction = service\n"
                           "[class 1]\ncycle = 40 ms\ntolerance = 40 ms\nprograms = O\n"
                           "[io]\ndriver = rs\n");
    pthread_t client;
    assert_int_equal(pthread_create(&client, NULL, rs_client, rt), 0);
    /* 3 x 40 ms, the 240 ms overrun, the resume, 3 cycles, the second overrun: ~0.8 s. */
    PlcRunLimits lim = {0, 1500 * MS, NULL};
    PlcRtReport rep;
    assert_int_equal(plc_rt_run(rt, &lim, NULL, &rep), 0);
    assert_int_equal(pthread_join(client, NULL), 0);
    return rt;
}

static void test_rt_service_reset(void **state)
{
    (void)state;
    PlcRuntime *rt = NULL;
    for (int attempt = 1; attempt <= RT_ATTEMPTS; attempt++) {
        if (rt)
            plc_runtime_destroy(rt);
        rt = run_reset_once();
        if (rt->violations == 2 && rt->viol[0].cycle == 3)
            break;
        print_message("host stall: %llu violation(s), the first on cycle %llu; again\n",
                      (unsigned long long)rt->violations, (unsigned long long)rt->viol[0].cycle);
    }
    assert_int_equal(RS.reset_rc, PLC_OK);
    assert_int_equal(RS.reset_again_rc, PLC_ERR_STATE); /* service mode already left */
    assert_int_equal(rt->service_resets, 1);
    /* Runs 1-3 before service mode, 4-6 after the reset, none after the second overrun. */
    assert_int_equal(RS.n, 6);
    print_message("reset at %.1f ms after %d runs; resumed on cycle %llu\n",
                  (double)RS.reset_ns / 1e6, RS.runs_at_reset, (unsigned long long)RS.cyc[3]);
    for (int i = 0; i < 3; i++)
        assert_int_equal(RS.cyc[i], (uint64_t)i + 1);
    /* Back on the grid: cycle numbers on, consecutive again, and the first released after
     * the reset (the cycles in between, incl. those run 3 kept from starting, not run). */
    assert_true((int64_t)(RS.cyc[3] - 1) * CYCLE_MS * MS >= RS.reset_ns);
    assert_int_equal(RS.cyc[4], RS.cyc[3] + 1);
    assert_int_equal(RS.cyc[5], RS.cyc[3] + 2);
    /* Two violations, each on its overrunning cycle: the cycles not run are none. */
    assert_int_equal(rt->violations, 2);
    assert_int_equal(rt->viol[0].cycle, 3);
    assert_int_equal(rt->viol[1].cycle, RS.cyc[5]);
    assert_int_equal(rt->viol[1].release_ns, (int64_t)(RS.cyc[5] - 1) * CYCLE_MS * MS);
    assert_true(rt->service_mode);          /* the second one was not reset */
    assert_int_equal(safe_stops, 2);        /* the reset armed the hooks again */
    /* The bus ran throughout and saw service mode come, go with the reset, and come again. */
    assert_int_equal(RS.nseen, 4);
    assert_int_equal(RS.seen[0], 0);
    assert_int_equal(RS.seen[1], 1);
    assert_int_equal(RS.seen[2], 0);
    assert_int_equal(RS.seen[3], 1);
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
    plc_registry_clear();
    plc_io_registry_clear();
}

/* The cycles that class #1's 240 ms cycle 3 keeps from starting, and with SCHED_FIFO class
 * #2 that it keeps off the CPU, are flagged by the watchdog at their deadlines, while the
 * burn still runs: not only when they finally get to run. */
static const PlcViolation *find_violation(const PlcRuntime *rt, int class_index, uint64_t cycle)
{
    uint32_t n = rt->nviol_reserved < PLC_MAX_VIOLATION_RECORDS ? rt->nviol_reserved
                                                                : PLC_MAX_VIOLATION_RECORDS;
    for (uint32_t i = 0; i < n; i++)
        if (rt->viol[i].class_index == class_index && rt->viol[i].cycle == cycle)
            return &rt->viol[i];
    return NULL;
}

static void test_rt_cycles_kept_from_starting(void **state)
{
    (void)state;
    plc_registry_clear();
    PlcProgram o = {"O", NULL, o_cyclic, NULL, NULL};
    assert_int_equal(plc_register_program(&o), 0);
    PlcRuntime *rt = start("[system]\ntick = 1 ms\nreaction = log\n"
                           "[class 1]\ncycle = 40 ms\ntolerance = 40 ms\nprograms = O\n"
                           "[class 2]\ncycle = 40 ms\ntolerance = 40 ms\n");
    PlcRunLimits lim = {6, 0, NULL};
    PlcRtReport rep;
    assert_int_equal(plc_rt_run(rt, &lim, NULL, &rep), 0);
    /* Cycle 4 of class #1: released at 120 ms, deadline 200 ms, cannot start before cycle 3
     * (released at 80 ms) has burnt its 240 ms, at 320 ms at the earliest. */
    int64_t burn_end = (2 * CYCLE_MS + BURN_MS) * MS;
    const PlcViolation *v = find_violation(rt, 0, 4);
    assert_non_null(v);
    assert_int_equal(v->program, PLC_PROG_NOT_STARTED);
    assert_int_equal(v->start_ns, -1);
    assert_int_equal(v->release_ns, 3 * CYCLE_MS * MS);
    assert_true(v->detected_ns >= 5 * CYCLE_MS * MS && v->detected_ns < burn_end);
    const PlcViolation *own = find_violation(rt, 0, 3);
    assert_non_null(own);
    assert_true(own->detected_ns <= v->detected_ns); /* in deadline order (or one pass) */
    if (rep.realtime) {
        /* Class #2 (same CPU, lower priority), cycle 3 released with class #1's at 80 ms (or
         * cycle 4 at 120 ms, had it slipped in first), cannot run either. */
        const PlcViolation *w = find_violation(rt, 1, 3);
        if (!w || w->program != PLC_PROG_NOT_STARTED)
            w = find_violation(rt, 1, 4);
        assert_non_null(w);
        assert_int_equal(w->program, PLC_PROG_NOT_STARTED);
        assert_true(w->detected_ns >= w->release_ns + 2 * CYCLE_MS * MS && w->detected_ns < burn_end);
    }
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

/* --- preemption: class #1 keeps cycling while class #2 burns 60 ms of CPU on the same CPU */

static volatile uint64_t fast_cycles;
static uint64_t during_burn;
/* Atomic: class #2 reads the count while class #1 adds to it. */
static void fast_cyclic(PlcContext *ctx, void *u)
{
    (void)ctx;
    (void)u;
    __atomic_add_fetch(&fast_cycles, 1, __ATOMIC_RELAXED);
}
static void slow_cyclic(PlcContext *ctx, void *u)
{
    (void)ctx;
    (void)u;
    uint64_t before = __atomic_load_n(&fast_cycles, __ATOMIC_RELAXED);
    plc_burn_cpu_ns(60 * MS);
    during_burn = __atomic_load_n(&fast_cycles, __ATOMIC_RELAXED) - before;
}

static void test_rt_preemption(void **state)
{
    (void)state;
    plc_registry_clear();
    PlcProgram f = {"Fast", NULL, fast_cyclic, NULL, NULL}, s = {"Slow", NULL, slow_cyclic, NULL, NULL};
    assert_int_equal(plc_register_program(&f), 0);
    assert_int_equal(plc_register_program(&s), 0);
    fast_cycles = during_burn = 0;
    PlcRuntime *rt = start("[system]\ntick = 1 ms\nreaction = log\n"
                           "[class 1]\ncycle = 2 ms\ntolerance = 2 ms\nprograms = Fast\n"
                           "[class 2]\ncycle = 200 ms\ntolerance = 200 ms\nprograms = Slow\n");
    PlcRunLimits lim = {60, 0, NULL};
    PlcRtReport rep;
    assert_int_equal(plc_rt_run(rt, &lim, NULL, &rep), 0);
    print_message("class #1 cycles during class #2's 60 ms burn: %llu (%s)\n",
                  (unsigned long long)during_burn, rep.realtime ? "SCHED_FIFO" : "ordinary threads");
    assert_int_equal(rt->prof[1].cycles, 1);
    /* Net run time is the program's own CPU time: the 60 ms burn, not the preemptions. */
    int slow = plc_config_find_program(&cfg, "Slow");
    assert_true(rt->prog[slow].net.max_ns >= 60 * MS);
    assert_true(rt->prog[slow].net.max_ns < 66 * MS);
    if (rep.realtime)
        assert_true(during_burn >= 15);  /* ~30 cycles of 2 ms in 60 ms; 0 without preemption */
    else
        assert_true(during_burn >= 1);   /* time sharing still lets class #1 run */
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

/* --- the stop flag (set by the Ctrl-C / SIGTERM handler) ends an unlimited run ------------ */

static volatile sig_atomic_t stop_flag;
static void *raise_stop_after_100ms(void *arg)
{
    (void)arg;
    struct timespec ts = {0, 100000000L};
    nanosleep(&ts, NULL);
    __atomic_store_n(&stop_flag, 1, __ATOMIC_RELEASE); /* from a thread, not a handler */
    return NULL;
}

static void test_rt_stop_flag_then_exit_functions(void **state)
{
    (void)state;
    plc_registry_clear();
    exits = 0;
    PlcProgram a = {"A", NULL, NULL, o_exit, NULL};
    assert_int_equal(plc_register_program(&a), 0);
    PlcRuntime *rt = start("[system]\ntick = 1 ms\nreaction = log\n"
                           "[class 1]\ncycle = 2 ms\ntolerance = 2 ms\nprograms = A\n");
    stop_flag = 0;
    pthread_t th;
    assert_int_equal(pthread_create(&th, NULL, raise_stop_after_100ms, NULL), 0);
    PlcRunLimits lim = {0, 0, &stop_flag}; /* no cycle or time limit: only the flag stops it */
    PlcRtReport rep;
    assert_int_equal(plc_rt_run(rt, &lim, NULL, &rep), 0);
    pthread_join(th, NULL);
    /* The flag came 100 ms after the call, 80 ms after the 20 ms start delay: cycles ran. */
    assert_true(rt->prof[0].cycles >= 1);
    assert_true(rt->prof[0].cycles <= (uint64_t)(rt->elapsed_ns / (2 * MS)) + 1); /* on the grid */
    assert_int_equal(exits, 0);
    plc_runtime_exit(rt);
    assert_int_equal(exits, 1);
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

/* --- without real-time rights: ordinary threads, said once; memory not locked, said -------- */

/* In a child: drop the capabilities in mask (all below 32). 0 on success. */
static int drop_capabilities(uint32_t mask)
{
    struct __user_cap_header_struct hdr = {_LINUX_CAPABILITY_VERSION_3, 0};
    struct __user_cap_data_struct data[2];
    if (syscall(SYS_capget, &hdr, data) != 0)
        return -1;
    data[0].effective &= ~mask;
    data[0].permitted &= ~mask;
    data[0].inheritable &= ~mask;
    return syscall(SYS_capset, &hdr, data) == 0 ? 0 : -1;
}

static int rights_dropped; /* set in the child by drop_realtime_rights */

/* ASan, LSan and TSan replace mlockall by a no-op that reports success (locking their
 * terabytes of shadow memory could hang the kernel), so under them the child below would
 * see its memory "locked". In those builds the runtime's call binds to this program's own
 * mlockall instead: the sanitizers' no-op as long as the rights are there, and the real
 * system call once the child has dropped them, which the kernel then refuses at once
 * (no CAP_IPC_LOCK and RLIMIT_MEMLOCK below the process size) before it touches a page. */
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define PLC_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define PLC_TEST_SANITIZED 1
#endif
#endif
#ifdef PLC_TEST_SANITIZED
int mlockall(int flags)
{
    return rights_dropped ? (int)syscall(SYS_mlockall, flags) : 0;
}
#endif

/* In a child: no CAP_SYS_NICE / CAP_IPC_LOCK and no rlimits that would allow SCHED_FIFO or
 * mlockall without them, as for an ordinary user. 0 on success. */
static int drop_realtime_rights(void)
{
    struct rlimit none = {0, 0}, small = {64 * 1024, 64 * 1024};
    if (drop_capabilities((1u << CAP_SYS_NICE) | (1u << CAP_IPC_LOCK)) != 0 ||
        setrlimit(RLIMIT_RTPRIO, &none) != 0 || setrlimit(RLIMIT_MEMLOCK, &small) != 0)
        return -1;
    rights_dropped = 1;
    return 0;
}

/* Child exit status: 0 all as expected, else which check failed. */
static int run_without_rights(void)
{
    if (drop_realtime_rights() != 0)
        return 10;
    PlcRuntime *rt = start("[system]\ntick = 1 ms\nreaction = log\n"
                           "[class 1]\ncycle = 2 ms\ntolerance = 2 ms\n"
                           "[class 2]\ncycle = 4 ms\ntolerance = 4 ms\n");
    FILE *log = tmpfile();
    rt->log_file = log;
    PlcRunLimits lim = {5, 0, NULL};
    PlcRtReport rep;
    if (plc_rt_run(rt, &lim, NULL, &rep) != 0)
        return 11;
    if (rep.realtime || rep.locked || rt->prof[0].cycles != 5)
        return 12;
    static char text[4096];
    plc_test_read_log(log, text, sizeof text);
    const char *said = strstr(text, "SCHED_FIFO not permitted");
    if (!said || strstr(said + 1, "SCHED_FIFO not permitted")) /* said exactly once */
        return 13;
    if (!strstr(said, "running as ordinary threads, timing is NOT guaranteed"))
        return 14;
    if (!strstr(text, "plc: mlockall failed (") || strstr(text, "mlockall failed (Success)"))
        return 15;
    plc_runtime_destroy(rt);
    return 0;
}

/* Child exit status: 0 when a run whose threads cannot be created fails cleanly, saying why. */
static int run_without_threads(void)
{
    /* One process for this user, and an ordinary user (root is exempt from the limit):
     * pthread_create fails with EAGAIN. */
    struct rlimit one = {1, 1};
    if (setrlimit(RLIMIT_NPROC, &one) != 0 || (getuid() == 0 && setuid(65534) != 0))
        return 10;
    PlcRuntime *rt = start("[system]\ntick = 1 ms\n[class 1]\ncycle = 2 ms\ntolerance = 2 ms\n");
    FILE *log = tmpfile();
    rt->log_file = log;
    PlcRunLimits lim = {5, 0, NULL};
    PlcRtReport rep;
    if (plc_rt_run(rt, &lim, NULL, &rep) != -1)
        return 11;
    static char text[4096];
    plc_test_read_log(log, text, sizeof text);
    if (!strstr(text, "plc: cannot start a task class thread: "))
        return 12;
    plc_runtime_destroy(rt);
    return 0;
}

static void expect_child_ok(int (*fn)(void))
{
    plc_registry_clear();
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0)
        _exit(fn());
    int st;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), 0);
}

static void test_rt_without_rights(void **state)
{
    (void)state;
    expect_child_ok(run_without_rights);
}

static void test_rt_threads_cannot_start(void **state)
{
    (void)state;
    expect_child_ok(run_without_threads);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rt_cycles_in_order),
        cmocka_unit_test(test_rt_overrun_service_mode),
        cmocka_unit_test(test_rt_overrun_log_only),
        cmocka_unit_test(test_rt_service_reset),
        cmocka_unit_test(test_rt_cycles_kept_from_starting),
        cmocka_unit_test(test_rt_preemption),
        cmocka_unit_test(test_rt_stop_flag_then_exit_functions),
        cmocka_unit_test(test_rt_without_rights),
        cmocka_unit_test(test_rt_threads_cannot_start),
    };
    plc_rt_lock();
    return cmocka_run_group_tests(tests, NULL, NULL);
}
