/* test_plc_record.c -- the per-cycle record: every class-#1 cycle of a 60 s emulated run is
 * in the ring, in order, none lost; a consumer that stops reading for 1 s (emulated, and in
 * real time) is told a gap of exactly the records dropped; class #1's emulated timeline is the
 * same with the ring as without; what open refuses, and why. */
#define _GNU_SOURCE /* flock (plc_rt_lock.h) */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "plc_runtime/plc_emulate.h"
#include "plc_runtime/plc_rt.h"
#include "tests/plc_runtime/plc_rt_lock.h"
#include "tests/plc_runtime/plc_test.h"

#define MS 1000000LL
#define S 1000000000LL

static PlcConfig cfg;

/* Class #1's Count.k: its cycle number, written each cycle. */
static int pv_k;
static int count_init(PlcContext *ctx, void *u)
{
    (void)u;
    pv_k = plc_pv_declare(ctx, "Count.k", 0.0);
    return pv_k >= 0 ? 0 : -1;
}
static void count_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    plc_pv_write(ctx, pv_k, (double)plc_cycle_count(ctx));
}

/* With an I/O driver the emulator calls the consumer at every class-#1 release. */
static void null_cycle(PlcIoBus *bus, int64_t t_ns, void *u) { (void)bus, (void)t_ns, (void)u; }

static int setup(void **state)
{
    (void)state;
    plc_registry_clear();
    plc_io_registry_clear();
    PlcProgram count = {"Count", count_init, count_cyclic, NULL, NULL};
    PlcIoDriver bus = {"nullbus", NULL, null_cycle, NULL, NULL};
    assert_int_equal(plc_register_program(&count), PLC_OK);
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

/* Class #1 every 1 ms (Count), a busier class #2 every 10 ms that class #1 preempts. */
#define TABLE "[system]\ntick = 1 ms\ncost_model = fixed\ncost = 100 us\nreaction = log\n" \
              "[class 1]\ncycle = 1 ms\ntolerance = 1 ms\nprograms = Count\n"            \
              "[class 2]\ncycle = 10 ms\ntolerance = 10 ms\nprograms = Busy\n"           \
              "[program Busy]\nbusy = 3 ms\n"                                            \
              "[io]\ndriver = nullbus\n"

static const char *const NAMES[] = {"Count.k", "Hmi.x"};

/* The consumer: reads what is there unless paused; checks the records against the cycle
 * numbering (each record's cycle = the last one + 1 + its gap). */
typedef struct Consumer {
    PlcRuntime *rt;
    int rec;
    int64_t pause_from, pause_to;  /* emulated: no reads at instants in (from, to) */
    uint64_t records, last_cycle, gaps, gap_records, max_gap;
    long wrong;                    /* out of order, a value of another cycle, a wrong time */
} Consumer;

static void consume(Consumer *c, int64_t period_ns)
{
    PlcCycleRecord r;
    double k, x;
    void *outs[2] = {&k, &x};
    while (plc_client_record_read(c->rt, c->rec, &r, outs) == 1) {
        c->records++;
        c->wrong += r.cycle != c->last_cycle + 1 + r.gap_before;
        c->wrong += k != (double)r.cycle;                       /* the value of that cycle */
        c->wrong += r.t_ns != (int64_t)(r.cycle - 1) * period_ns; /* its release */
        c->wrong += x != 2.5;                                   /* an input class #1 latched */
        if (r.gap_before) {
            c->gaps++;
            c->gap_records += r.gap_before;
            c->max_gap = r.gap_before > c->max_gap ? r.gap_before : c->max_gap;
        }
        c->last_cycle = r.cycle;
    }
}

static void between(PlcRuntime *rt, int64_t t_ns, void *user)
{
    Consumer *c = user;
    (void)rt;
    if (t_ns > c->pause_from && t_ns < c->pause_to)
        return;
    consume(c, MS);
}

/* A 60 s emulated run; with_ring: a record of Count.k and Hmi.x of capacity, read by c. */
static PlcRuntime *run_60s(int with_ring, int capacity, Consumer *c)
{
    char why[256];
    PlcRuntime *rt = plc_test_create(&cfg, TABLE, 1, 0);
    assert_true(plc_client_declare_lreal(rt, "Hmi.x", 2.5) >= 0);
    char err[PLC_ERR_MAX + 128];
    assert_int_equal(plc_runtime_init(rt, err, sizeof err), 0);
    c->rt = rt;
    if (with_ring) {
        c->rec = plc_client_record_open(rt, NAMES, 2, capacity, why, sizeof why);
        assert_int_equal(c->rec, 0);
        plc_runtime_set_between(rt, between, c);
    }
    PlcRunLimits lim = {0, 60 * S, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), 0);
    if (with_ring)
        consume(c, MS); /* the last cycles, ended after the last bus instant */
    return rt;
}

static void test_every_cycle_of_60s_in_order(void **state)
{
    (void)state;
    Consumer c = {.pause_from = -1, .pause_to = -1};
    PlcRuntime *rt = run_60s(1, 64, &c);
    /* 60 s of a 1 ms class: 60000 cycles, each one record, numbered 1..60000. */
    assert_int_equal(rt->prof[0].cycles, 60000);
    assert_int_equal(c.records, 60000);
    assert_int_equal(c.last_cycle, 60000);
    assert_int_equal(c.gaps, 0);
    assert_int_equal(c.wrong, 0);
    assert_int_equal(plc_client_record_lost(rt, c.rec), 0);
    PlcClassProfile with[PLC_CLASS_COUNT];
    memcpy(with, rt->prof, sizeof with);
    plc_runtime_destroy(rt);
    /* Class #1 unaffected: the emulated timeline (every class's profile) is the same
     * without the ring. */
    Consumer none = {0};
    rt = run_60s(0, 0, &none);
    assert_memory_equal(with, rt->prof, sizeof with);
    plc_runtime_destroy(rt);
}

static void test_a_pause_of_1s_is_a_counted_gap(void **state)
{
    (void)state;
    /* No reads at the bus instants strictly between 10 s and 11 s: the 1000 cycles that end
     * in that second (10001..11000) meet a ring of 100 that was empty at 10 s, so the first
     * 100 are kept and 900 dropped; the record of cycle 11001 says so. */
    Consumer c = {.pause_from = 10 * S, .pause_to = 11 * S};
    PlcRuntime *rt = run_60s(1, 100, &c);
    assert_int_equal(rt->prof[0].cycles, 60000);
    assert_int_equal(c.gaps, 1);
    assert_int_equal(c.gap_records, 1000 - 100);
    assert_int_equal(plc_client_record_lost(rt, c.rec), 900);
    assert_int_equal(c.records + c.gap_records, 60000);
    assert_int_equal(c.last_cycle, 60000);
    assert_int_equal(c.wrong, 0);
    plc_runtime_destroy(rt);
}

static void test_open_refusals(void **state)
{
    (void)state;
    char why[256] = "";
    PlcRuntime *rt = plc_test_create(&cfg, TABLE, 1, 0);
    assert_true(plc_client_declare_lreal(rt, "Hmi.x", 2.5) >= 0);
    assert_int_equal(plc_client_record_open(rt, NAMES, 2, 8, why, sizeof why), PLC_ERR_STATE);
    assert_non_null(strstr(why, "after plc_runtime_init"));
    char err[PLC_ERR_MAX + 128];
    assert_int_equal(plc_runtime_init(rt, err, sizeof err), 0);
    const char *const bad[] = {"Count.k", "Count.nosuch"};
    assert_int_equal(plc_client_record_open(rt, bad, 2, 8, why, sizeof why), PLC_ERR_NOT_FOUND);
    assert_non_null(strstr(why, "'Count.nosuch'"));
    assert_int_equal(plc_client_record_open(rt, NAMES, 0, 8, why, sizeof why), PLC_ERR_ARG);
    assert_non_null(strstr(why, "0 variables"));
    assert_int_equal(plc_client_record_open(rt, NAMES, 2, 0, why, sizeof why), PLC_ERR_ARG);
    assert_non_null(strstr(why, "capacity 0"));
    assert_int_equal(plc_client_record_open(rt, NAMES, 2, PLC_RECORD_CAPACITY_MAX + 1, why,
                                            sizeof why), PLC_ERR_ARG);
    assert_int_equal(plc_client_record_open(NULL, NAMES, 2, 8, why, sizeof why), PLC_ERR_ARG);
    assert_int_equal(plc_client_record_open(rt, NULL, 2, 8, why, sizeof why), PLC_ERR_ARG);
    /* Refused opens took no slot: four fit, the fifth is refused. */
    for (int i = 0; i < PLC_RECORDS_MAX; i++)
        assert_int_equal(plc_client_record_open(rt, NAMES, 2, 8, why, sizeof why), i);
    assert_int_equal(plc_client_record_open(rt, NAMES, 2, 8, why, sizeof why), PLC_ERR_FULL);
    assert_non_null(strstr(why, "records are open already"));
    PlcCycleRecord r;
    double k, x;
    void *outs[2] = {&k, &x};
    assert_int_equal(plc_client_record_read(rt, PLC_RECORDS_MAX, &r, outs), PLC_ERR_HANDLE);
    assert_int_equal(plc_client_record_read(rt, -1, &r, outs), PLC_ERR_HANDLE);
    assert_int_equal(plc_client_record_read(rt, 0, NULL, outs), PLC_ERR_ARG);
    void *holes[2] = {&k, NULL};
    assert_int_equal(plc_client_record_read(rt, 0, &r, holes), PLC_ERR_ARG);
    assert_int_equal(plc_client_record_read(rt, 0, &r, outs), 0); /* nothing yet */
    assert_int_equal(plc_client_record_lost(rt, 9), 0);
    plc_runtime_destroy(rt);
}

/* A ring beyond PLC_RECORD_BYTES_MAX is refused with its size. */
static void test_open_refuses_too_much_memory(void **state)
{
    (void)state;
    char why[256] = "";
    PlcRuntime *rt = plc_test_create(&cfg, TABLE, 1, 0);
    static const PlcType big = PLC_ARRAY_TYPE(&plc_type_lreal, 4096); /* 32 KiB */
    assert_true(plc_client_declare(rt, "Hmi.big", &big, "", 0, NULL) >= 0);
    char err[PLC_ERR_MAX + 128];
    assert_int_equal(plc_runtime_init(rt, err, sizeof err), 0);
    const char *const names[] = {"Hmi.big"};
    /* (24 + 32768) bytes x 10000 records = 328 MB > 256 MiB */
    assert_int_equal(plc_client_record_open(rt, names, 1, 10000, why, sizeof why), PLC_ERR_FULL);
    assert_non_null(strstr(why, "327920000 bytes"));
    assert_int_equal(plc_client_record_open(rt, names, 1, 100, why, sizeof why), 0);
    plc_runtime_destroy(rt);
}

/* Fields in any order and parts of variables: each value where its out says, whether
 * class #1 copies it alone or with its neighbours in one block. */
static void test_fields_in_declared_order(void **state)
{
    (void)state;
    char why[256], err[PLC_ERR_MAX + 128];
    PlcRuntime *rt = plc_test_create(&cfg, TABLE, 1, 0);
    static const PlcType three = PLC_ARRAY_TYPE(&plc_type_dint, 3);
    const int32_t v3[3] = {7, 8, 9};
    assert_true(plc_client_declare_lreal(rt, "Hmi.x", 2.5) >= 0);
    assert_true(plc_client_declare_lreal(rt, "Hmi.y", -4.0) >= 0);
    assert_true(plc_client_declare(rt, "Hmi.v", &three, "", 0, v3) >= 0);
    assert_int_equal(plc_runtime_init(rt, err, sizeof err), 0);
    const char *const names[] = {"Hmi.x", "Hmi.y", "Hmi.v", "Hmi.v[2]", "Hmi.x", "Count.k"};
    int rec = plc_client_record_open(rt, names, 6, 4, why, sizeof why);
    assert_int_equal(rec, 0);
    for (uint64_t k = 1; k <= 3; k++) {
        plc_class_begin(rt, 0, k, (int64_t)(k - 1) * MS);
        plc_class_run_program(rt, 0, 0);
        plc_class_end(rt, 0);
    }
    PlcCycleRecord r;
    double x, y, x2, kv;
    int32_t v[3], v2;
    void *outs[6] = {&x, &y, v, &v2, &x2, &kv};
    for (uint64_t k = 1; k <= 3; k++) {
        assert_int_equal(plc_client_record_read(rt, rec, &r, outs), 1);
        assert_int_equal(r.cycle, k);
        assert_int_equal(r.t_ns, (int64_t)(k - 1) * MS);
        assert_int_equal(r.gap_before, 0);
        assert_true(x == 2.5 && y == -4.0 && x2 == 2.5 && kv == (double)k);
        assert_true(v[0] == 7 && v[1] == 8 && v[2] == 9 && v2 == 9);
    }
    assert_int_equal(plc_client_record_read(rt, rec, &r, outs), 0);
    plc_runtime_destroy(rt);
}

/* --- real time: the consumer on its own thread sleeps 1 s in the middle of the run --- */
static volatile int stop;

static void *rt_consumer(void *arg)
{
    Consumer *c = arg;
    uint64_t seen = 0;
    int slept = 0;
    while (!__atomic_load_n(&stop, __ATOMIC_ACQUIRE)) {
        plc_client_wait_handover(c->rt, seen, 50 * MS, &seen);
        consume(c, 2 * MS);
        if (!slept && seen >= 200) {   /* 0.4 s into the run */
            nanosleep(&(struct timespec){1, 0}, NULL);
            slept = 1;
        }
    }
    return NULL;
}

#define TABLE_RT "[system]\ntick = 1 ms\nreaction = log\n" \
                 "[class 1]\ncycle = 2 ms\ntolerance = 2 ms\nprograms = Count\n"

static void test_realtime_consumer_asleep_for_1s(void **state)
{
    (void)state;
    char why[256], err[PLC_ERR_MAX + 128];
    plc_rt_lock();
    PlcRuntime *rt = plc_test_create(&cfg, TABLE_RT, 0, 0);
    assert_true(plc_client_declare_lreal(rt, "Hmi.x", 2.5) >= 0);
    assert_int_equal(plc_runtime_init(rt, err, sizeof err), 0);
    Consumer c = {.rt = rt};
    c.rec = plc_client_record_open(rt, NAMES, 2, 100, why, sizeof why);
    assert_int_equal(c.rec, 0);
    pthread_t th;
    __atomic_store_n(&stop, 0, __ATOMIC_RELEASE);
    pthread_create(&th, NULL, rt_consumer, &c);
    PlcRunLimits lim = {1000, 0, NULL};   /* 2 s */
    PlcRtReport rep;
    assert_int_equal(plc_rt_run(rt, &lim, NULL, &rep), 0);
    __atomic_store_n(&stop, 1, __ATOMIC_RELEASE);
    pthread_join(th, NULL);
    consume(&c, 2 * MS);
    uint64_t lost = plc_client_record_lost(rt, c.rec);
    print_message("%llu cycles: %llu records, %llu gap(s) of %llu records (largest %llu), "
                  "%llu lost\n", (unsigned long long)rt->prof[0].cycles,
                  (unsigned long long)c.records, (unsigned long long)c.gaps,
                  (unsigned long long)c.gap_records, (unsigned long long)c.max_gap,
                  (unsigned long long)lost);
    assert_int_equal(rt->prof[0].cycles, 1000);
    assert_int_equal(c.wrong, 0);
    /* 1 s asleep is 500 cycles of 2 ms against a ring of 100: records were dropped, and
     * every one dropped was told as a gap (the ring had room again before the run ended),
     * so records + gaps are every cycle. */
    assert_true(c.gaps >= 1 && lost > 0);
    assert_int_equal(c.gap_records, lost);
    assert_int_equal(c.records + lost, 1000);
    assert_int_equal(c.last_cycle, 1000);
    plc_runtime_destroy(rt);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_every_cycle_of_60s_in_order, setup, teardown),
        cmocka_unit_test_setup_teardown(test_a_pause_of_1s_is_a_counted_gap, setup, teardown),
        cmocka_unit_test_setup_teardown(test_open_refusals, setup, teardown),
        cmocka_unit_test_setup_teardown(test_fields_in_declared_order, setup, teardown),
        cmocka_unit_test_setup_teardown(test_open_refuses_too_much_memory, setup, teardown),
        cmocka_unit_test_setup_teardown(test_realtime_consumer_asleep_for_1s, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
