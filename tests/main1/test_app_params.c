/* test_app_params.c -- the application's parameter set in the process image (app_params.h):
 * a new set written by a client transaction into Main1.param_request, checked by
 * robot_param_validate in ParamCheck (class #8, never in class #1), applied whole by Main1
 * at rest on PARAM_SET (Initial asked again when a dynamic model may use it, the cycle after
 * the set came into force, not in it); a refused set changes nothing and its reason
 * is answered; Main1.param is RETAIN and comes back on a warm restart. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <unistd.h>

#include <cmocka.h>

#include "robot/dynmodel.h"
#include "tests/main1/main1_harness.h"

/* ParamCheck runs every 1250 class-#1 cycles (500 ms): the answer comes within two. */
#define PARAM_ANSWER_CYCLES 2600

static ModelParamSet param_in_force(void)
{
    ModelParamSet p;
    assert_int_equal(plc_client_read(H.rt, H.pv_param, &model_type_param_set, &p), 0);
    return p;
}

static uint32_t initial_count(void)
{
    ModelInitialRequest r;
    assert_int_equal(plc_client_read(H.rt, H.pv_initial, &model_type_initial_request, &r), 0);
    return r.count;
}

static void write_request(const RobotParameter *P)
{
    AppParamRequest rq = {.counter = ++H.param_counter, .P = *P};
    PlcTx tx;
    assert_int_equal(plc_client_begin(H.rt, &tx), PLC_OK);
    assert_int_equal(plc_client_tx_write(&tx, H.pv_prq, &app_param_request_type, &rq), PLC_OK);
    assert_int_equal(plc_client_commit(&tx), PLC_OK);
}

static MainReply param_set(const RobotParameter *P)
{
    write_request(P);
    return h_send((MainCommand){.code = CMD_PARAM_SET}, PARAM_ANSWER_CYCLES);
}

/* A 0.25 kg payload (MODEL.md's mismatch case): validated, applied whole, generation + 1.
 * With the exact model as feed-forward nothing reads Initial.output: it is not asked. */
static void test_valid_set_applied(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_cycles(3);
    ModelParamSet before = param_in_force();
    assert_int_equal(before.generation, 1);
    uint32_t ini = initial_count();
    RobotParameter P = before.P;
    P.MassLoad = 0.25;
    MainReply r = param_set(&P);
    if (!r.accepted)
        fail_msg("refused: %s", r.reason);
    h_cycle();
    ModelParamSet now = param_in_force();
    assert_int_equal(now.generation, 2);
    assert_memory_equal(&now.P, &P, sizeof P);
    h_cycles(5);
    assert_true(initial_count() == ini);
    h_finish();
}

/* With ff = dm (a dynamic model may start at this pose from Initial, 8.2) the new set gets a
 * new Initial at the rest pose: asked in the second cycle after the answer. The answer's
 * cycle copies the set, the next one brings it into force (path, exact model, FK for the new
 * set: tasks/README.md, Measured costs), and Initial's ~10,500 instructions come one cycle
 * later, not on top of those. */
static ModelInitialOutput initial_output(void)
{
    ModelInitialOutput o;
    int h = plc_client_find(H.rt, MODEL_PV_INITIAL_OUTPUT);
    assert_true(h >= 0);
    assert_int_equal(plc_client_read(H.rt, h, &model_type_initial_output, &o), 0);
    return o;
}

static void test_initial_after_set_with_dm(void **state)
{
    (void)state;
    static const char *const table =   /* h_table with the application's Initial */
        "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\n"
        "programs = FakeBus, AxisConfig, Main1, Axis_00, Axis_01, Axis_02, Axis_03, Initial, "
        "ErrorHandling\n"
        "[class 3]\ncycle = 3.2 ms\ntolerance = 3.2 ms\nprograms = FakeDM1\n"
        "[class 5]\ncycle = 62.4 ms\ntolerance = 62.4 ms\nprograms = FakeDM2\n"
        "[class 8]\ncycle = 500 ms\ntolerance = 500 ms\nprograms = ParamCheck\n";
    h_start(table);
    h_motors_on(MODEL_FF_EXACT);
    h_cycles(5);
    assert_int_equal(initial_count(), 0);   /* the exact model: nothing reads Initial.output */
    assert_true(h_send((MainCommand){.code = CMD_FF_SOURCE, .ff = MODEL_FF_DM,
                                     .switchspeed = 0.5}, 10).accepted);
    h_cycles(5);
    assert_int_equal(initial_count(), 1);   /* the home pose, asked once after FF_SOURCE dm */
    assert_int_equal(initial_output().count, 1);
    assert_int_equal(initial_output().param_generation, 1);
    RobotParameter P = param_in_force().P;
    P.MassLoad = 0.25;
    MainReply r = param_set(&P);
    if (!r.accepted)
        fail_msg("refused: %s", r.reason);
    assert_int_equal(param_in_force().generation, 2);
    h_cycle();                               /* the set comes into force */
    assert_int_equal(initial_count(), 1);
    h_cycle();                               /* Initial asked for it, and answered */
    assert_int_equal(initial_count(), 2);
    ModelInitialOutput o = initial_output();
    assert_int_equal(o.count, 2);
    assert_int_equal(o.param_generation, 2);
    assert_int_equal(o.status, DYNMODEL_OK);
    h_cycles(20);
    assert_int_equal(initial_count(), 2);    /* once */
    h_finish();
}

/* An invalid set: refused with the validator's reason naming the field; nothing changes. */
static void test_invalid_set_refused(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_cycles(3);
    ModelParamSet before = param_in_force();
    uint32_t ini = initial_count();
    RobotParameter P = before.P;
    P.MassLoad = 0.3;        /* a good field with a bad one: all or nothing */
    P.GearRatio = -22.0;
    MainReply r = param_set(&P);
    assert_false(r.accepted);
    assert_non_null(strstr(r.reason, "parameter set refused:"));
    assert_non_null(strstr(r.reason, "GearRatio"));
    h_cycle();
    ModelParamSet now = param_in_force();
    assert_memory_equal(&now, &before, sizeof now);
    assert_true(initial_count() == ini);
    h_finish();
}

/* Not at rest: refused at once; a request changed while it was being checked: refused. */
static void test_only_at_rest_and_unchanged(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_motors_on(MODEL_FF_EXACT);
    ModelParamSet before = param_in_force();
    RobotParameter P = before.P;
    P.MassLoad = 0.25;
    write_request(&P);
    assert_true(h_move(-0.1, -0.75, 0.3, 80.0).accepted);
    h_until_state(STATE_MOVING, 100);
    MainReply r = h_send((MainCommand){.code = CMD_PARAM_SET}, 10);
    assert_false(r.accepted);
    assert_string_equal(r.reason, "parameter set: only at rest in STATE_WAIT");
    h_until_state(STATE_WAIT, 10000);
    write_request(&P);
    MainCommand c = {.code = CMD_PARAM_SET, .counter = ++H.counter};
    h_write_command(&c);
    h_cycle();
    P.MassLoad = 0.5;
    write_request(&P);       /* a new set before the first was answered */
    for (int k = 0; k < PARAM_ANSWER_CYCLES && h_reply().ack_counter != c.counter; k++)
        h_cycle();
    r = h_reply();
    assert_false(r.accepted);
    assert_string_equal(r.reason, "parameter set: the request changed before it was applied");
    ModelParamSet now = param_in_force();
    assert_memory_equal(&now, &before, sizeof before);
    h_finish();
}

/* Main1.param is RETAIN: saved atomically by the runtime, back on a warm restart, and Main1
 * works with it (its home pose from the restored set). */
static void test_retained(void **state)
{
    (void)state;
    char dir[] = "/tmp/main1_retainXXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[64];
    snprintf(path, sizeof path, "%s/plc.retain", dir);
    h_start_retain(h_table_no_dm, path);
    PlcPvInfo info;
    assert_int_equal(plc_client_info(H.rt, H.pv_param, &info), 0);
    assert_true(info.flags & PLC_PV_RETAIN);
    RobotParameter P = param_in_force().P;
    P.MassLoad = 0.25;
    assert_true(param_set(&P).accepted);
    h_cycle();
    char err[256];   /* the save the runtime makes periodically and at the end of a run */
    assert_int_equal(plc_retain_save(H.rt, path, err, sizeof err), 0);
    h_finish();
    h_start_retain(h_table_no_dm, path);
    h_cycle();
    ModelParamSet now = param_in_force();
    assert_int_equal(now.generation, 2);
    assert_true(now.P.MassLoad == 0.25);
    h_motors_on(MODEL_FF_EXACT);   /* at home with the restored set */
    assert_true(h_status().at_home);
    h_finish();
    unlink(path);
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_valid_set_applied),
        cmocka_unit_test(test_initial_after_set_with_dm),
        cmocka_unit_test(test_invalid_set_refused),
        cmocka_unit_test(test_only_at_rest_and_unchanged),
        cmocka_unit_test(test_retained),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
