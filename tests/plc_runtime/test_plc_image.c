/* test_plc_image.c -- the process image: declaration rules and the byte layout, the hand-over
 * between producers, and a two-CPU stress in which one task class writes a STRUCT and an ARRAY
 * coherently and another must never latch a torn copy of either. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "plc_runtime/plc_image.h"
#include "tests/plc_runtime/plc_pv_test.h"
#include "tests/plc_runtime/plc_test.h"

static PlcPvTable table;
static PlcArena img, other, scratch;

static void test_declare_refusals(void **state)
{
    (void)state;
    memset(&table, 0, sizeof table);
    double one = 1.5;
    static const PlcType empty_array = PLC_ARRAY_TYPE(&plc_type_lreal, 0);
    assert_int_equal(plc_pv_table_declare(&table, "x", &plc_type_lreal, "m", 0, 0, &one), 0);
    assert_int_equal(plc_pv_table_declare(&table, "x", &plc_type_lreal, "", 0, 1, NULL), PLC_ERR_DUPLICATE);
    assert_int_equal(plc_pv_table_declare(&table, "", &plc_type_lreal, "", 0, 1, NULL), PLC_ERR_ARG);
    assert_int_equal(plc_pv_table_declare(&table, "z", &plc_type_lreal, "", 0, PLC_PRODUCERS, NULL),
                     PLC_ERR_ARG);
    assert_int_equal(plc_pv_table_declare(&table, "z", &plc_type_lreal, "a unit far too long", 0, 1,
                                          NULL), PLC_ERR_ARG);
    assert_int_equal(plc_pv_table_declare(&table, "z", &plc_type_lreal, "", 0x80, 1, NULL), PLC_ERR_ARG);
    assert_int_equal(plc_pv_table_declare(&table, "z", NULL, "", 0, 1, NULL), PLC_ERR_TYPE);
    assert_int_equal(plc_pv_table_declare(&table, "z", &empty_array, "", 0, 1, NULL), PLC_ERR_TYPE);
    assert_int_equal(plc_pv_table_find(&table, "x"), 0);
    assert_int_equal(plc_pv_table_find(&table, "nope"), PLC_ERR_NOT_FOUND);
    assert_null(plc_pv_table_var(&table, 1));
}

/* Every variable starts on an 8-byte boundary (LREAL, LINT need it), whatever came before. */
static void test_layout_is_aligned(void **state)
{
    (void)state;
    memset(&table, 0, sizeof table);
    static const PlcType msg = PLC_STRING_TYPE(5); /* 6 bytes */
    assert_int_equal(plc_pv_table_declare(&table, "b", &plc_type_bool, "", 0, 0, NULL), 0);
    assert_int_equal(plc_pv_table_declare(&table, "s", &msg, "", 0, 0, NULL), 1);
    assert_int_equal(plc_pv_table_declare(&table, "d", &plc_type_lreal, "", 0, 0, NULL), 2);
    assert_int_equal(table.var[0].offset, 0);
    assert_int_equal(table.var[1].offset, 8);
    assert_int_equal(table.var[1].size, 6);
    assert_int_equal(table.var[2].offset, 16);
    assert_int_equal(table.used, 24);
}

/* The arena and the table have fixed sizes: the variable that does not fit is refused. */
static void test_full_arena_and_table(void **state)
{
    (void)state;
    memset(&table, 0, sizeof table);
    static const PlcType half = PLC_ARRAY_TYPE(&plc_type_lreal, PLC_IMAGE_BYTES / 16);
    assert_int_equal(plc_pv_table_declare(&table, "h1", &half, "", 0, 0, NULL), 0);
    assert_int_equal(plc_pv_table_declare(&table, "h2", &half, "", 0, 0, NULL), 1);
    assert_int_equal(plc_pv_table_declare(&table, "one_more", &plc_type_bool, "", 0, 0, NULL),
                     PLC_ERR_FULL);
    memset(&table, 0, sizeof table);
    char name[16];
    for (int i = 0; i < PLC_PV_MAX; i++) {
        snprintf(name, sizeof name, "f%d", i);
        assert_int_equal(plc_pv_table_declare(&table, name, &plc_type_bool, "", 0, 0, NULL), i);
    }
    assert_int_equal(plc_pv_table_declare(&table, "one_too_many", &plc_type_bool, "", 0, 0, NULL),
                     PLC_ERR_FULL);
}

static void test_handover_between_producers(void **state)
{
    (void)state;
    memset(&table, 0, sizeof table);
    double x0 = 1.5, y0 = 2.5, y = 9.0;
    assert_int_equal(plc_pv_table_declare(&table, "x", &plc_type_lreal, "", 0, 0, &x0), 0);
    assert_int_equal(plc_pv_table_declare(&table, "y", &plc_type_lreal, "", 0, 3, &y0), 1);
    plc_pv_table_seal(&table);
    memset(&img, 0, sizeof img);
    plc_pv_latch(&table, 3, &img, &scratch); /* producer 3 makes y: it keeps its own value */
    double got;
    memcpy(&got, img.b + table.var[0].offset, 8);
    assert_true(got == 1.5);
    memcpy(&got, img.b + table.var[1].offset, 8);
    assert_true(got == 0.0);
    memcpy(img.b + table.var[1].offset, &y, 8);
    plc_pv_publish(&table, 3, &img);
    memset(&other, 0, sizeof other);
    plc_pv_latch(&table, 0, &other, &scratch);
    memcpy(&got, other.b + table.var[1].offset, 8);
    assert_true(got == 9.0);
    memcpy(&got, other.b + table.var[0].offset, 8);
    assert_true(got == 0.0); /* its own variable is not overwritten by the latch */
}

/* --- two task classes on two CPUs --------------------------------------------------------- */

typedef struct AxisSignals {  /* a PLCopen block's signals, every member from one counter */
    double position;          /* rad */
    double velocity;          /* rad/s */
    int64_t count;
    int32_t state;
    uint8_t enable;
    char message[11];
} AxisSignals;
static const PlcType MSG = PLC_STRING_TYPE(10);
static const PlcMember AXIS_MEMBERS[] = {
    PLC_MEMBER(AxisSignals, position, &plc_type_lreal, "rad"),
    PLC_MEMBER(AxisSignals, velocity, &plc_type_lreal, "rad/s"),
    PLC_MEMBER(AxisSignals, count, &plc_type_lint, ""),
    PLC_MEMBER(AxisSignals, state, &plc_type_dint, ""),
    PLC_MEMBER(AxisSignals, enable, &plc_type_bool, ""),
    PLC_MEMBER(AxisSignals, message, &MSG, ""),
};
static const PlcType AXIS_TYPE = PLC_STRUCT_TYPE(AxisSignals, AXIS_MEMBERS, 6);
#define NQ 64
static const PlcType Q_TYPE = PLC_ARRAY_TYPE(&plc_type_lreal, NQ); /* a joint vector, long */

static int pv_axis, pv_q;
static int writer_init(PlcContext *ctx, void *u)
{
    (void)u;
    pv_axis = plc_pv_declare_typed(ctx, "axis.signals", &AXIS_TYPE, "", 0, NULL);
    pv_q = plc_pv_declare_typed(ctx, "axis.q", &Q_TYPE, "rad", 0, NULL);
    return pv_axis >= 0 && pv_q >= 0 ? 0 : -1;
}

static int stop; /* set by the main thread, read by both workers: atomic (TSan) */
static uint64_t torn, reads, writes;
static int64_t latest_seen;

static void *writer_class(void *arg)
{
    PlcRuntime *rt = arg;
    PlcContext *ctx = &rt->ctx[1];
    AxisSignals *a;
    double *q;
    assert_int_equal(plc_pv_edit(ctx, pv_axis, &AXIS_TYPE, (void **)&a), PLC_OK);
    assert_int_equal(plc_pv_edit(ctx, pv_q, &Q_TYPE, (void **)&q), PLC_OK);
    for (uint64_t k = 1; !__atomic_load_n(&stop, __ATOMIC_ACQUIRE); k++) {
        a->position = a->velocity = (double)k;
        a->count = (int64_t)k;
        a->state = (int32_t)k;
        a->enable = (uint8_t)(k & 1);
        snprintf(a->message, sizeof a->message, "%010llu", (unsigned long long)(k % 10000000000ULL));
        for (int i = 0; i < NQ; i++)
            q[i] = (double)k;
        plc_class_end(rt, 1); /* the hand-over at the end of class #2's cycle */
        writes = k;
    }
    return NULL;
}

/* 1 if the struct and the array latched are one publication (0: the initial, all zero). */
static int coherent(const AxisSignals *a, const double *q)
{
    char want[16] = "";
    uint64_t k = (uint64_t)a->count;
    if (k > 0)
        snprintf(want, sizeof want, "%010llu", (unsigned long long)(k % 10000000000ULL));
    if (a->position != (double)k || a->velocity != (double)k || a->state != (int32_t)k ||
        a->enable != (uint8_t)(k & 1) || strcmp(a->message, want) != 0)
        return 0;
    for (int i = 0; i < NQ; i++)
        if (q[i] != (double)k) /* the array from the same publication as the struct */
            return 0;
    return 1;
}

static void *reader_class(void *arg)
{
    PlcRuntime *rt = arg;
    PlcContext *ctx = &rt->ctx[0];
    const AxisSignals *a;
    const double *q;
    assert_int_equal(plc_pv_view(ctx, pv_axis, &AXIS_TYPE, (const void **)&a), PLC_OK);
    assert_int_equal(plc_pv_view(ctx, pv_q, &Q_TYPE, (const void **)&q), PLC_OK);
    int64_t last = 0;
    for (uint64_t cycle = 1; !__atomic_load_n(&stop, __ATOMIC_ACQUIRE); cycle++) {
        plc_class_begin(rt, 0, cycle, 0); /* class #1's latch at its cycle start */
        reads++;
        if (!coherent(a, q) || a->count < last)
            torn++; /* a mix of two publications, or time running backwards */
        last = a->count;
    }
    latest_seen = last;
    return NULL;
}

static void test_struct_and_array_never_torn_on_two_cpus(void **state)
{
    (void)state;
    PlcConfig cfg;
    plc_registry_clear();
    PlcProgram w = {"Writer", writer_init, NULL, NULL, NULL};
    assert_int_equal(plc_register_program(&w), PLC_OK);
    PlcRuntime *rt = plc_test_start(&cfg, "[class 1]\ncycle = 0.4 ms\ntolerance = 0 ms\n"
                                          "programs = Idle\n[program Idle]\nbusy = 1 us\n"
                                          "[class 2]\ncycle = 2 ms\ntolerance = 0 ms\n"
                                          "programs = Writer\n", 0, 0);
    pthread_t wt, rd;
    __atomic_store_n(&stop, 0, __ATOMIC_RELEASE);
    torn = reads = writes = 0;
    pthread_create(&wt, NULL, writer_class, rt);
    pthread_create(&rd, NULL, reader_class, rt);
    pv_test_pin(wt, 1);
    pv_test_pin(rd, 0);
    struct timespec ts = {0, 500000000L};
    nanosleep(&ts, NULL);
    __atomic_store_n(&stop, 1, __ATOMIC_RELEASE);
    pthread_join(wt, NULL);
    pthread_join(rd, NULL);
    print_message("%llu publications, %llu latches, %llu kept the previous copy (overtaken), "
                  "%llu torn\n", (unsigned long long)writes, (unsigned long long)reads,
                  (unsigned long long)rt->pv.stale_copies, (unsigned long long)torn);
    assert_true(reads > 1000 && writes > 1000);
    assert_true(latest_seen > 1000);          /* the reader followed many publications */
    assert_true(rt->pv.stale_copies < reads); /* most latches got through */
    assert_int_equal(torn, 0);                /* and none was ever a mix of two publications */
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_declare_refusals),
        cmocka_unit_test(test_layout_is_aligned),
        cmocka_unit_test(test_full_arena_and_table),
        cmocka_unit_test(test_handover_between_producers),
        cmocka_unit_test(test_struct_and_array_never_torn_on_two_cpus),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
