/* test_plc_tx.c -- transactions of non-cyclic writers: a full RobotParameter written field by
 * field inside one transaction is latched by a cyclic class whole or not at all (every field
 * from one version), deterministically and under contention on two CPUs; abort drops the
 * writes; one transaction per field, by contrast, is seen half done. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "tests/plc_runtime/plc_pv_test.h"
#include "tests/plc_runtime/plc_test.h"

static PlcConfig cfg;
static int pv_param;
static PlcPvRef field_ref[ROBOT_FIELDS_MAX];

/* A runtime whose non-cyclic side produces the parameter set in force, at version 0. */
static PlcRuntime *start_with_parameter(void)
{
    char err[PLC_ERR_MAX + 128], path[PLC_PV_NAME_MAX + 64];
    PlcRuntime *rt = plc_test_create(&cfg, "[class 1]\ncycle = 0.4 ms\ntolerance = 0 ms\n"
                                          "programs = Idle\n[program Idle]\nbusy = 1 us\n", 0, 0);
    RobotParameter p;
    robot_fill_version(&p, 0);
    pv_param = plc_client_declare(rt, "robot.parameter", robot_param_type(), "", 0, &p);
    assert_true(pv_param >= 0);
    if (plc_runtime_init(rt, err, sizeof err) != 0)
        fail_msg("init: %s", err);
    for (int i = 0; i < robot_param_field_count; i++) {
        snprintf(path, sizeof path, "robot.parameter.%s", robot_param_fields[i].name);
        assert_int_equal(plc_client_ref(rt, path, &field_ref[i]), PLC_OK);
    }
    return rt;
}

/* What class #1 sees of the parameter set at its next cycle start. */
static const RobotParameter *latched(PlcRuntime *rt)
{
    const void *p;
    plc_class_begin(rt, 0, 1, 0);
    assert_int_equal(plc_pv_view(&rt->ctx[0], pv_param, robot_param_type(), &p), PLC_OK);
    return p;
}

/* Write version k field by field (the HMI's way: one field per edit) into tx. */
static void write_version(PlcTx *tx, uint64_t k)
{
    for (int i = 0; i < robot_param_field_count; i++) {
        double v = robot_version_value(k, i);
        assert_int_equal(plc_client_tx_write_ref(tx, &field_ref[i], &v), PLC_OK);
    }
}

static void test_half_written_transaction_is_not_seen(void **state)
{
    (void)state;
    PlcRuntime *rt = start_with_parameter();
    PlcTx tx;
    assert_int_equal(plc_client_begin(rt, &tx), PLC_OK);
    for (int i = 0; i < robot_param_field_count / 2; i++) {
        double v = robot_version_value(1, i);
        assert_int_equal(plc_client_tx_write_ref(&tx, &field_ref[i], &v), PLC_OK);
    }
    assert_int_equal(robot_version_of(latched(rt)), 0);   /* none of it yet */
    for (int i = robot_param_field_count / 2; i < robot_param_field_count; i++) {
        double v = robot_version_value(1, i);
        assert_int_equal(plc_client_tx_write_ref(&tx, &field_ref[i], &v), PLC_OK);
    }
    assert_int_equal(plc_client_commit(&tx), PLC_OK);
    assert_int_equal(robot_version_of(latched(rt)), 1);   /* all of it at once */
    plc_runtime_destroy(rt);
}

static void test_abort_drops_the_writes(void **state)
{
    (void)state;
    PlcRuntime *rt = start_with_parameter();
    PlcTx tx;
    RobotParameter p;
    assert_int_equal(plc_client_begin(rt, &tx), PLC_OK);
    write_version(&tx, 5);
    /* Inside the transaction the writer reads its own staged values... */
    assert_int_equal(plc_client_read(rt, pv_param, robot_param_type(), &p), PLC_OK);
    assert_int_equal(robot_version_of(&p), 5);
    plc_client_abort(&tx);
    /* ...and after the abort neither it nor a class ever sees them. */
    assert_int_equal(plc_client_read(rt, pv_param, robot_param_type(), &p), PLC_OK);
    assert_int_equal(robot_version_of(&p), 0);
    assert_int_equal(robot_version_of(latched(rt)), 0);
    assert_int_equal(plc_client_tx_write_ref(&tx, &field_ref[0], &p.RAD), PLC_ERR_ARG); /* closed */
    assert_int_equal(plc_client_commit(&tx), PLC_ERR_ARG);
    plc_runtime_destroy(rt);
}

/* The control: one transaction per field is what the runtime did before (a publish per
 * value); a class latching in between sees a parameter set of two versions. */
static void test_one_commit_per_field_is_seen_half_done(void **state)
{
    (void)state;
    PlcRuntime *rt = start_with_parameter();
    for (int i = 0; i < robot_param_field_count / 2; i++) {
        PlcTx tx;
        double v = robot_version_value(1, i);
        assert_int_equal(plc_client_begin(rt, &tx), PLC_OK);
        assert_int_equal(plc_client_tx_write_ref(&tx, &field_ref[i], &v), PLC_OK);
        assert_int_equal(plc_client_commit(&tx), PLC_OK);
    }
    assert_int_equal(robot_version_of(latched(rt)), -1);
    plc_runtime_destroy(rt);
}

/* --- contention: a writer thread on CPU 1, class #1 latching on CPU 0 --------------------- */

static volatile int stop;
static uint64_t commits, latches, mixed, backwards;

static void *hmi_writer(void *arg)
{
    PlcRuntime *rt = arg;
    for (uint64_t k = 1; !stop; k++) {
        PlcTx tx;
        assert_int_equal(plc_client_begin(rt, &tx), PLC_OK);
        write_version(&tx, k);
        assert_int_equal(plc_client_commit(&tx), PLC_OK);
        commits = k;
    }
    return NULL;
}

static void *cyclic_reader(void *arg)
{
    PlcRuntime *rt = arg;
    long long last = 0;
    while (!stop) {
        long long k = robot_version_of(latched(rt));
        latches++;
        if (k < 0)
            mixed++;
        else if (k < last)
            backwards++;
        else
            last = k;
    }
    return NULL;
}

static void test_transactions_seen_whole_under_contention(void **state)
{
    (void)state;
    PlcRuntime *rt = start_with_parameter();
    pthread_t w, r;
    stop = 0;
    commits = latches = mixed = backwards = 0;
    pthread_create(&w, NULL, hmi_writer, rt);
    pthread_create(&r, NULL, cyclic_reader, rt);
    pv_test_pin(w, 1);
    pv_test_pin(r, 0);
    struct timespec ts = {0, 400000000L};
    nanosleep(&ts, NULL);
    stop = 1;
    pthread_join(w, NULL);
    pthread_join(r, NULL);
    print_message("%llu transactions of %d fields, %llu latches, %llu stale, %llu mixed\n",
                  (unsigned long long)commits, robot_param_field_count, (unsigned long long)latches,
                  (unsigned long long)rt->pv.stale_copies, (unsigned long long)mixed);
    assert_true(commits > 1000 && latches > 1000);
    assert_int_equal(mixed, 0);       /* every latch: every field from one version */
    assert_int_equal(backwards, 0);   /* and versions only move forward */
    plc_runtime_destroy(rt);
}

static void test_transaction_refusals(void **state)
{
    (void)state;
    PlcRuntime *rt = plc_test_create(&cfg, "[class 1]\ncycle = 0.4 ms\ntolerance = 0 ms\n"
                                          "programs = Idle\n[program Idle]\nbusy = 1 us\n", 0, 0);
    PlcTx tx;
    assert_int_equal(plc_client_begin(rt, &tx), PLC_ERR_STATE); /* before the start */
    assert_int_equal(plc_client_begin(NULL, &tx), PLC_ERR_ARG);
    assert_int_equal(plc_client_begin(rt, NULL), PLC_ERR_ARG);
    assert_int_equal(plc_client_commit(NULL), PLC_ERR_ARG);
    plc_client_abort(NULL); /* no crash */
    plc_runtime_destroy(rt);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_half_written_transaction_is_not_seen),
        cmocka_unit_test(test_abort_drops_the_writes),
        cmocka_unit_test(test_one_commit_per_field_is_seen_half_done),
        cmocka_unit_test(test_transactions_seen_whole_under_contention),
        cmocka_unit_test(test_transaction_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
