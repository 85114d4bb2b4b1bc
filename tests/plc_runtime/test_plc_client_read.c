/* test_plc_client_read.c -- reading for clients: a snapshot of several variables is one
 * hand-over state (a class writes a pair with one counter each cycle; no snapshot sees the
 * two differ, emulated and with threads on two CPUs), the generation of a variable grows by
 * exactly one per hand-over of its producer, and a client waits for class #1's hand-over
 * instead of polling (real time), or is answered at once (emulated). */
#define _GNU_SOURCE /* flock (plc_rt_lock.h), CPU_SET (plc_pv_test.h) */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "plc_runtime/plc_clock.h"
#include "plc_runtime/plc_emulate.h"
#include "plc_runtime/plc_rt.h"
#include "tests/plc_runtime/plc_pv_test.h"
#include "tests/plc_runtime/plc_rt_lock.h"
#include "tests/plc_runtime/plc_test.h"

#define MS 1000000LL

static PlcConfig cfg;

/* --- the producer: Pair.a and Pair.b, both the class's cycle count, written one after the
 * other in its cycle (a reader between the two hand-overs of a class would see them
 * differ) --- */
static int pv_a, pv_b;
static int pair_init(PlcContext *ctx, void *u)
{
    (void)u;
    pv_a = plc_pv_declare(ctx, "Pair.a", 0.0);
    pv_b = plc_pv_declare(ctx, "Pair.b", 0.0);
    return pv_a >= 0 && pv_b >= 0 ? 0 : -1;
}
static void pair_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    plc_pv_write(ctx, pv_a, (double)plc_cycle_count(ctx));
    plc_pv_write(ctx, pv_b, (double)plc_cycle_count(ctx));
}

/* A bus without variables: with an I/O driver the emulator calls the non-cyclic world at
 * every class-#1 release (plc_runtime_set_between). */
static void null_cycle(PlcIoBus *bus, int64_t t_ns, void *u) { (void)bus, (void)t_ns, (void)u; }

static int setup(void **state)
{
    (void)state;
    plc_registry_clear();
    plc_io_registry_clear();
    PlcProgram pair = {"Pair", pair_init, pair_cyclic, NULL, NULL};
    PlcIoDriver bus = {"nullbus", NULL, null_cycle, NULL, NULL};
    assert_int_equal(plc_register_program(&pair), PLC_OK);
    assert_int_equal(plc_io_register_driver(&bus), PLC_OK);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    plc_registry_clear();
    plc_io_registry_clear();
    return 0;
}

/* Pair in class #2 (2 ms), class #1 (1 ms) with a fixed-cost idle program, the null bus. */
#define TABLE "[system]\ntick = 1 ms\ncost_model = fixed\ncost = 100 us\nreaction = log\n" \
              "[class 1]\ncycle = 1 ms\ntolerance = 1 ms\nprograms = Idle\n"             \
              "[program Idle]\nbusy = 50 us\n"                                          \
              "[class 2]\ncycle = 2 ms\ntolerance = 2 ms\nprograms = Pair\n"            \
              "[io]\ndriver = nullbus\n"

static void refs_of_pair(PlcRuntime *rt, PlcPvRef refs[2])
{
    assert_int_equal(plc_client_ref(rt, "Pair.a", &refs[0]), PLC_OK);
    assert_int_equal(plc_client_ref(rt, "Pair.b", &refs[1]), PLC_OK);
}

static void test_refusals_change_nothing(void **state)
{
    (void)state;
    PlcRuntime *rt = plc_test_start(&cfg, TABLE, 1, 0);
    PlcPvRef refs[2];
    refs_of_pair(rt, refs);
    double a = -7.0, b = -7.0;
    void *outs[2] = {&a, &b};
    assert_int_equal(plc_client_read_many(NULL, refs, outs, 2, NULL), PLC_ERR_ARG);
    assert_int_equal(plc_client_read_many(rt, NULL, outs, 2, NULL), PLC_ERR_ARG);
    assert_int_equal(plc_client_read_many(rt, refs, NULL, 2, NULL), PLC_ERR_ARG);
    assert_int_equal(plc_client_read_many(rt, refs, outs, -1, NULL), PLC_ERR_ARG);
    PlcPvRef bad[2] = {refs[0], {999, 0, &plc_type_lreal}};
    assert_int_equal(plc_client_read_many(rt, bad, outs, 2, NULL), PLC_ERR_HANDLE);
    bad[1] = (PlcPvRef){refs[1].pv, 4, &plc_type_lreal}; /* 8 bytes from 4 of an 8-byte one */
    assert_int_equal(plc_client_read_many(rt, bad, outs, 2, NULL), PLC_ERR_TYPE);
    bad[1] = (PlcPvRef){refs[1].pv, 0, NULL};
    assert_int_equal(plc_client_read_many(rt, bad, outs, 2, NULL), PLC_ERR_ARG);
    void *holes[2] = {&a, NULL};
    assert_int_equal(plc_client_read_many(rt, refs, holes, 2, NULL), PLC_ERR_ARG);
    /* Every ref is checked before a copy: the good first one was not read either. */
    assert_true(a == -7.0 && b == -7.0);
    assert_int_equal(plc_client_read_many(rt, refs, outs, 0, NULL), PLC_OK); /* nothing asked */
    assert_int_equal(plc_client_generation(rt, 999), 0);
    assert_int_equal(plc_client_generation(NULL, refs[0].pv), 0);
    uint64_t n;
    assert_int_equal(plc_client_wait_handover(rt, 0, -1, &n), PLC_ERR_ARG);
    assert_int_equal(plc_client_wait_handover(NULL, 0, 0, &n), PLC_ERR_ARG);
    plc_runtime_destroy(rt);
}

/* Before the start the values are the declared initial ones, generation 0; the start hands
 * them over once (generation 1). A part of a variable at an odd offset reads byte-exact. */
static void test_before_and_at_the_start(void **state)
{
    (void)state;
    PlcRuntime *rt = plc_test_create(&cfg, TABLE, 1, 0);
    int ext = plc_client_declare_lreal(rt, "Hmi.x", 2.5);
    assert_true(ext >= 0);
    static const PlcType bytes8 = PLC_ARRAY_TYPE(&plc_type_usint, 8);
    uint8_t pattern[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    int raw = plc_client_declare(rt, "Hmi.raw", &bytes8, "", 0, pattern);
    assert_true(raw >= 0);
    PlcPvRef r[2];
    assert_int_equal(plc_client_ref(rt, "Hmi.x", &r[0]), PLC_OK);
    assert_int_equal(plc_client_ref(rt, "Hmi.raw[3]", &r[1]), PLC_OK);
    double x = 0;
    uint8_t b3 = 0;
    void *outs[2] = {&x, &b3};
    uint64_t gens[2] = {99, 99};
    assert_int_equal(plc_client_read_many(rt, r, outs, 2, gens), PLC_OK);
    assert_true(x == 2.5 && b3 == 4);
    assert_int_equal(gens[0], 0);
    assert_int_equal(plc_client_generation(rt, ext), 0);
    char err[PLC_ERR_MAX + 128];
    assert_int_equal(plc_runtime_init(rt, err, sizeof err), 0);
    x = 0;
    b3 = 0;
    assert_int_equal(plc_client_read_many(rt, r, outs, 2, gens), PLC_OK);
    assert_true(x == 2.5 && b3 == 4);
    assert_int_equal(gens[0], 1);
    assert_int_equal(gens[1], 1);
    /* A commit with writes is one hand-over of the non-cyclic world; inside its own open
     * transaction a client reads what it wrote, the others the last commit. */
    PlcTx tx;
    assert_int_equal(plc_client_begin(rt, &tx), PLC_OK);
    assert_int_equal(plc_client_tx_write_lreal(&tx, ext, 3.5), PLC_OK);
    assert_int_equal(plc_client_read_many(rt, r, outs, 1, gens), PLC_OK);
    assert_true(x == 3.5);
    assert_int_equal(plc_client_commit(&tx), PLC_OK);
    assert_int_equal(plc_client_generation(rt, ext), 2);
    assert_int_equal(plc_client_begin(rt, &tx), PLC_OK);
    assert_int_equal(plc_client_commit(&tx), PLC_OK); /* no writes: nothing handed over */
    assert_int_equal(plc_client_generation(rt, ext), 2);
    plc_runtime_destroy(rt);
}

/* --- emulated: the client at every bus instant --- */
typedef struct EmuSeen {
    long snapshots, differ, gen_wrong, wait_wrong;
    uint64_t last_handovers;
} EmuSeen;

static void emu_client(PlcRuntime *rt, int64_t t_ns, void *user)
{
    EmuSeen *s = user;
    (void)t_ns;
    PlcPvRef refs[2];
    refs_of_pair(rt, refs);
    double a, b;
    void *outs[2] = {&a, &b};
    uint64_t gens[2];
    assert_int_equal(plc_client_read_many(rt, refs, outs, 2, gens), PLC_OK);
    s->snapshots++;
    s->differ += a != b;
    /* Class #2's generation: the start's publication, then one per cycle end; the pair
     * holds that cycle's number. Both variables are of one producer: one generation. */
    s->gen_wrong += gens[0] != gens[1] || gens[0] != 1 + rt->prof[1].cycles ||
                    (double)(gens[0] - 1) != a || plc_client_generation(rt, pv_a) != gens[0];
    /* Emulated, a wait answers at once: 1 for a hand-over after the one given, else 0. */
    uint64_t h = plc_client_handovers(rt), n = 0;
    s->wait_wrong += h != rt->prof[0].cycles;
    s->wait_wrong += plc_client_wait_handover(rt, h, 1000 * MS, &n) != 0 || n != h;
    if (h > 0)
        s->wait_wrong += plc_client_wait_handover(rt, h - 1, 1000 * MS, &n) != 1 || n != h;
    /* One class-#1 cycle (1 ms) between two bus instants (1 ms apart). */
    s->wait_wrong += s->snapshots > 1 && h != s->last_handovers + 1;
    s->last_handovers = h;
}

static void test_emulated_snapshot_and_generations(void **state)
{
    (void)state;
    PlcRuntime *rt = plc_test_start(&cfg, TABLE, 1, 0);
    EmuSeen s = {0};
    plc_runtime_set_between(rt, emu_client, &s);
    PlcRunLimits lim = {0, 10000 * MS, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), 0);
    /* A bus instant every 1 ms over 10 s: 10000, at 0 ms .. 9999 ms. */
    assert_int_equal(s.snapshots, 10000);
    assert_int_equal(s.differ, 0);
    assert_int_equal(s.gen_wrong, 0);
    assert_int_equal(s.wait_wrong, 0);
    assert_int_equal(rt->prof[1].cycles, 5000); /* 10 s of a 2 ms class */
    assert_int_equal(plc_client_generation(rt, pv_b), 1 + 5000);
    assert_int_equal(plc_client_handovers(rt), 10000);
    plc_runtime_destroy(rt);
}

/* --- threads on two CPUs: a class thread hands the pair over as fast as it can --- */
static volatile int stop;
static uint64_t writes;

static void *pair_class(void *arg)
{
    PlcRuntime *rt = arg;
    for (uint64_t k = 1; !__atomic_load_n(&stop, __ATOMIC_ACQUIRE); k++) {
        plc_class_begin(rt, 1, k, 0);
        pair_cyclic(&rt->ctx[1], NULL);
        plc_class_end(rt, 1);
        writes = k;
    }
    return NULL;
}

typedef struct ThreadSeen {
    long snapshots, differ, backwards, busy, errors, pairs_read_apart, apart_differ;
} ThreadSeen;

/* No cmocka assertion off the main thread: what the reader saw is counted and asserted by
 * the test. */
static void *reader(void *arg)
{
    PlcRuntime *rt = arg;
    static ThreadSeen s;
    PlcPvRef refs[2];
    refs_of_pair(rt, refs);
    double last = 0;
    memset(&s, 0, sizeof s);
    while (!__atomic_load_n(&stop, __ATOMIC_ACQUIRE)) {
        double a, b;
        void *outs[2] = {&a, &b};
        uint64_t gens[2];
        int rc = plc_client_read_many(rt, refs, outs, 2, gens);
        if (rc == PLC_ERR_BUSY) {
            /* 1000 copies in a row overtaken: this writer hands over every ~0.1 us, a class
             * at most once a cycle (>= 100 us), so only this test gets here. */
            s.busy++;
            continue;
        }
        if (rc != PLC_OK) {
            s.errors++;
            continue;
        }
        s.snapshots++;
        s.differ += a != b || (double)(gens[0] - 1) != a;
        s.backwards += a < last;
        last = a;
        /* The defect the snapshot removes: the same two variables in two reads. */
        if (plc_client_read(rt, pv_a, &plc_type_lreal, &a) == PLC_OK &&
            plc_client_read(rt, pv_b, &plc_type_lreal, &b) == PLC_OK) {
            s.pairs_read_apart++;
            s.apart_differ += a != b;
        }
    }
    return &s;
}

static void test_snapshot_never_torn_on_two_cpus(void **state)
{
    (void)state;
    PlcRuntime *rt = plc_test_start(&cfg, TABLE, 0, 0);
    pthread_t wt, rd;
    void *res;
    __atomic_store_n(&stop, 0, __ATOMIC_RELEASE);
    pthread_create(&wt, NULL, pair_class, rt);
    pthread_create(&rd, NULL, reader, rt);
    pv_test_pin(wt, 1);
    pv_test_pin(rd, 0);
    nanosleep(&(struct timespec){0, 500000000L}, NULL);
    __atomic_store_n(&stop, 1, __ATOMIC_RELEASE);
    pthread_join(wt, NULL);
    pthread_join(rd, &res);
    const ThreadSeen *s = res;
    print_message("%llu hand-overs, %ld snapshots: %ld torn (%ld overtaken 1000 times); the "
                  "pair in two reads: %ld of %ld differ\n", (unsigned long long)writes,
                  s->snapshots, s->differ, s->busy, s->apart_differ, s->pairs_read_apart);
    assert_int_equal(s->errors, 0);
    assert_true(writes > 1000 && s->snapshots > 1000); /* they overlapped for long */
    assert_int_equal(s->differ, 0);
    assert_int_equal(s->backwards, 0);
    assert_true(s->apart_differ > 0); /* the same pair in two reads is torn: the check bites */
    assert_int_equal(plc_client_generation(rt, pv_a), 1 + writes);
    plc_runtime_destroy(rt);
}

/* --- real time: the pair in class #1, a client that waits for each hand-over --- */
typedef struct WaitSeen {
    PlcRuntime *rt;
    long wakes, timeouts, differ, not_newer;
} WaitSeen;

static void *waiting_client(void *arg)
{
    WaitSeen *s = arg;
    PlcPvRef refs[2];
    refs_of_pair(s->rt, refs);
    uint64_t seen = 0;
    while (!__atomic_load_n(&stop, __ATOMIC_ACQUIRE)) {
        uint64_t n;
        int rc = plc_client_wait_handover(s->rt, seen, 100 * MS, &n);
        if (rc != 1) {
            s->timeouts++;
            continue;
        }
        s->wakes++;
        s->not_newer += n <= seen;
        seen = n;
        double a, b;
        void *outs[2] = {&a, &b};
        assert_int_equal(plc_client_read_many(s->rt, refs, outs, 2, NULL), PLC_OK);
        s->differ += a != b;
    }
    return NULL;
}

#define TABLE_RT "[system]\ntick = 1 ms\nreaction = log\n" \
                 "[class 1]\ncycle = 2 ms\ntolerance = 2 ms\nprograms = Pair\n"

static void test_realtime_wait_for_the_handover(void **state)
{
    (void)state;
    plc_rt_lock();
    PlcRuntime *rt = plc_test_start(&cfg, TABLE_RT, 0, 0);
    WaitSeen s = {rt, 0, 0, 0, 0};
    pthread_t th;
    __atomic_store_n(&stop, 0, __ATOMIC_RELEASE);
    pthread_create(&th, NULL, waiting_client, &s);
    PlcRunLimits lim = {250, 0, NULL};  /* 0.5 s */
    PlcRtReport rep;
    assert_int_equal(plc_rt_run(rt, &lim, NULL, &rep), 0);
    __atomic_store_n(&stop, 1, __ATOMIC_RELEASE);
    pthread_join(th, NULL);
    print_message("%llu hand-overs, the client woken %ld times (%ld time-outs of 100 ms)\n",
                  (unsigned long long)plc_client_handovers(rt), s.wakes, s.timeouts);
    assert_int_equal(plc_client_handovers(rt), 250);
    /* Woken for hand-overs only, each newer than the last it saw; at most one per hand-over
     * (several when it was slower than class #1), and it followed the run. */
    assert_true(s.wakes >= 1 && s.wakes <= 250);
    assert_int_equal(s.not_newer, 0);
    assert_int_equal(s.differ, 0);
    /* No run: a wait ends with its time-out, with the count it had. */
    uint64_t n = 0;
    int64_t t0 = plc_mono_ns();
    assert_int_equal(plc_client_wait_handover(rt, 250, 20 * MS, &n), 0);
    assert_true(plc_mono_ns() - t0 >= 20 * MS);
    assert_int_equal(n, 250);
    assert_int_equal(plc_client_wait_handover(rt, 249, 20 * MS, &n), 1);
    plc_runtime_destroy(rt);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_refusals_change_nothing, setup, teardown),
        cmocka_unit_test_setup_teardown(test_before_and_at_the_start, setup, teardown),
        cmocka_unit_test_setup_teardown(test_emulated_snapshot_and_generations, setup, teardown),
        cmocka_unit_test_setup_teardown(test_snapshot_never_torn_on_two_cpus, setup, teardown),
        cmocka_unit_test_setup_teardown(test_realtime_wait_for_the_handover, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
