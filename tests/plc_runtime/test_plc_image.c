/* test_plc_image.c -- the process image hand-over: declaration rules, and a two-thread
 * stress of the lock-free double buffer (a reader must never see a mix of two publishes). */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <pthread.h>
#include <time.h>

#include <cmocka.h>

#include "plc_runtime/plc_image.h"

static PlcPvTable table;

static void test_declare_rules(void **state)
{
    (void)state;
    memset(&table, 0, sizeof table);
    assert_int_equal(plc_pv_table_declare(&table, "x", 0, 1.5), 0);
    assert_int_equal(plc_pv_table_declare(&table, "y", 3, 2.5), 1);
    assert_int_equal(plc_pv_table_declare(&table, "x", 1, 0.0), PLC_ERR_DUPLICATE);
    assert_int_equal(plc_pv_table_declare(&table, "", 1, 0.0), PLC_ERR_ARG);
    assert_int_equal(plc_pv_table_declare(&table, "z", PLC_PRODUCERS, 0.0), PLC_ERR_ARG);
    assert_int_equal(plc_pv_table_find(&table, "y"), 1);
    assert_int_equal(plc_pv_table_find(&table, "nope"), PLC_ERR_NOT_FOUND);
    plc_pv_table_seal(&table);
    double img[PLC_PV_MAX] = {0};
    plc_pv_latch(&table, 3, img); /* class index 3 produces y: it keeps its own value */
    assert_true(img[0] == 1.5);
    assert_true(img[1] == 0.0);
    img[1] = 9.0;
    plc_pv_publish(&table, 3, img);
    double other[PLC_PV_MAX] = {0};
    plc_pv_latch(&table, 0, other);
    assert_true(other[1] == 9.0);
    assert_true(other[0] == 0.0); /* its own variable is not overwritten by the latch */
    char name[16];
    for (int i = 2; i < PLC_PV_MAX; i++) {
        snprintf(name, sizeof name, "f%d", i);
        assert_int_equal(plc_pv_table_declare(&table, name, 0, 0.0), i);
    }
    assert_int_equal(plc_pv_table_declare(&table, "one_too_many", 0, 0.0), PLC_ERR_FULL);
}

#define NVARS 200
static volatile int stop;
static uint64_t torn, reads;

static void *writer(void *arg)
{
    (void)arg;
    static double img[PLC_PV_MAX];
    for (uint64_t k = 1; !__atomic_load_n(&stop, __ATOMIC_ACQUIRE); k++) {
        for (int i = 0; i < NVARS; i++)
            img[i] = (double)k;
        plc_pv_publish(&table, 1, img);
    }
    return NULL;
}

static void *reader(void *arg)
{
    (void)arg;
    static double img[PLC_PV_MAX];
    double last = 0;
    while (!__atomic_load_n(&stop, __ATOMIC_ACQUIRE)) {
        plc_pv_latch(&table, 0, img);
        reads++;
        for (int i = 1; i < NVARS; i++)
            if (img[i] != img[0]) {
                torn++;
                break;
            }
        if (img[0] < last)
            torn++; /* time never runs backwards either */
        last = img[0];
    }
    return NULL;
}

static void pin(pthread_t t, int cpu)
{
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    pthread_setaffinity_np(t, sizeof set, &set);
}

static void test_no_torn_copy_under_contention(void **state)
{
    (void)state;
    memset(&table, 0, sizeof table);
    char name[16];
    for (int i = 0; i < NVARS; i++) {
        snprintf(name, sizeof name, "v%d", i);
        assert_int_equal(plc_pv_table_declare(&table, name, 1, 0.0), i);
    }
    plc_pv_table_seal(&table);
    pthread_t w, r;
    stop = 0;
    torn = reads = 0;
    pthread_create(&w, NULL, writer, NULL);
    pthread_create(&r, NULL, reader, NULL);
    pin(w, 0);
    pin(r, 1);
    struct timespec ts = {0, 400000000L};
    nanosleep(&ts, NULL);
    __atomic_store_n(&stop, 1, __ATOMIC_RELEASE);
    pthread_join(w, NULL);
    pthread_join(r, NULL);
    print_message("%llu copies, %llu kept the previous copy (overtaken), %llu torn\n",
                  (unsigned long long)reads, (unsigned long long)table.stale_copies,
                  (unsigned long long)torn);
    assert_true(reads > 1000);
    assert_true(table.stale_copies < reads); /* most copies got through */
    assert_int_equal(torn, 0);               /* and none was ever a mix of two publishes */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_declare_rules),
        cmocka_unit_test(test_no_torn_copy_under_contention),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
