/* test_app_params.c -- the application's parameter set in the process image (app_params.h):
 * a new set written by a client transaction into Main1.param_request, checked by
 * robot_param_validate in ParamCheck (class #8, never in class #1), applied whole by Main1
 * at rest on PARAM_SET (Initial asked again when a dynamic model may use it, the cycle after
 * the set came into force, not in it); a refused set changes nothing and its reason
 * is answered; Main1.param is RETAIN and comes back on a warm restart, where the restore is
 * a load: a set the validator refuses is not applied (the defaults, the file kept aside), and
 * a set it accepts is the one Main1 and every consumer use, whatever its generation. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <unistd.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "robot/dynmodel.h"
#include "robot/kinematics.h"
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

/* The RETAIN file's lock (plc_retain.h: .NAME.lock beside it). */
static void unlink_lock(const char *dir)
{
    char lock[96];
    snprintf(lock, sizeof lock, "%s/.plc.retain.lock", dir);
    unlink(lock);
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
    unlink_lock(dir);
    assert_int_equal(rmdir(dir), 0);
}

/* A RETAIN image as an older build (or a damaged disk the checksum missed) could leave it:
 * the file saved now with edit() applied to the saved Main1.param, its checksum recomputed
 * as the format says (plc_retain.c's header: FNV-1a of everything before the last 8 bytes),
 * so only the restore's own checks can refuse it. */
static void save_edited(const char *path, void (*edit)(ModelParamSet *S, int k), int k)
{
    static unsigned char buf[1 << 16];
    char err[256];
    ModelParamSet S = param_in_force();
    assert_int_equal(plc_retain_save(H.rt, path, err, sizeof err), 0);
    FILE *f = fopen(path, "r+b");
    assert_non_null(f);
    size_t n = fread(buf, 1, sizeof buf, f);
    if (n < sizeof S + 40)
        fail_msg("%s: %zu bytes, a set is %zu", path, n, sizeof S);
    size_t at = 0;
    while (at + sizeof S <= n - 8 && memcmp(buf + at, &S, sizeof S) != 0)
        at++;
    assert_true(at + sizeof S <= n - 8);   /* the saved set, byte for byte */
    edit(&S, k);
    memcpy(buf + at, &S, sizeof S);
    uint64_t h = 14695981039346656037ULL;
    for (size_t i = 0; i < n - 8; i++)
        h = (h ^ buf[i]) * 1099511628211ULL;
    memcpy(buf + n - 8, &h, 8);
    rewind(f);
    assert_int_equal(fwrite(buf, 1, n, f), n);
    fclose(f);
}

/* Every kind's bad values of the fields the issue found restored unchecked. */
static void make_bad(ModelParamSet *S, int k)
{
    switch (k) {
    case 0: S->P.MassLoad = NAN; break;
    case 1: S->P.MassLoad = -5.0; break;
    case 2: S->P.GearRatio = 0.0; break;
    case 3: S->P.GearRatio = INFINITY; break;
    case 4: S->P.l3 = 0.0; break;
    case 5: S->P.MotorTorqueMax = 0.0; break;
    default: S->generation = 0; break;    /* no set at all */
    }
}
#define BAD_SETS 7

/* A restored set that the validator refuses (MassLoad NaN or -5 kg, GearRatio 0 or inf, l3
 * 0 m, MotorTorqueMax 0 N m, generation 0), in a file with a valid checksum: not applied, a
 * message naming the field, the defaults in force, the file kept aside byte for byte as
 * FILE.refused (the next save must not destroy it). Each used to be restored, no word. */
static void test_restore_refused_by_the_validator(void **state)
{
    (void)state;
    static unsigned char saved[1 << 16], aside_bytes[1 << 16];
    static const char *const field[BAD_SETS] = {"MassLoad", "MassLoad", "GearRatio", "GearRatio",
                                                 "l3", "MotorTorqueMax", "generation 0"};
    char dir[] = "/tmp/main1_badretainXXXXXX", path[64], aside[80], text[4096];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/plc.retain", dir);
    snprintf(aside, sizeof aside, "%s.refused", path);
    RobotParameter defaults;
    robot_param_default(&defaults);
    for (int k = 0; k < BAD_SETS; k++) {
        h_start_retain(h_table_no_dm, path);
        h_cycle();
        save_edited(path, make_bad, k);
        h_finish();
        FILE *f = fopen(path, "rb");
        size_t n = fread(saved, 1, sizeof saved, f);
        fclose(f);
        h_log = tmpfile();
        h_start_retain(h_table_no_dm, path);
        h_cycles(3);
        plc_test_read_log(h_log, text, sizeof text);
        h_log = NULL;
        if (!strstr(text, "Main1.param is refused by its check") || !strstr(text, field[k]) ||
            !strstr(text, "is kept as"))
            fail_msg("bad set %d (%s): the log says: %s", k, field[k], text);
        ModelParamSet now = param_in_force();
        assert_int_equal(now.generation, 1);               /* Main1's init: the defaults */
        assert_memory_equal(&now.P, &defaults, sizeof defaults);
        f = fopen(aside, "rb");
        assert_non_null(f);
        assert_int_equal(fread(aside_bytes, 1, sizeof aside_bytes, f), n);
        fclose(f);
        assert_memory_equal(saved, aside_bytes, n);
        h_finish();
        unlink(aside);
        unlink(path);
    }
    unlink_lock(dir);
    assert_int_equal(rmdir(dir), 0);
}

/* A default changed between two builds: the file holds generation 1 (what every start
 * declares) with the older build's forearm length, l3 + 10 mm. Restored, it is the set of
 * Main1 too, not only of the consumers that read Main1.param: the end of Main1's HOME move
 * is the restored set's FK of the zero angles, to rounding (a path ends on its target:
 * 1e-9 m), and the defaults' lies millimetres away (10 mm of forearm
 * at theta = 0 moves the plate by several mm: > 1 mm). Main1 used to keep what its init
 * derived from the defaults (the home pose, the workspace test, the Fig. 6.4 values),
 * compare the generation only and run a mixed set. */
static void lengthen_l3(ModelParamSet *S, int k)
{
    (void)k;
    S->P.l3 += 0.010;
    S->P.ThetaMin -= 0.05; /* rad: the longer forearm needs arm 1 at -0.701 rad in the workspace */
}

static void test_restored_set_is_main1s_whatever_its_generation(void **state)
{
    (void)state;
    char dir[] = "/tmp/main1_genretainXXXXXX", path[64];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/plc.retain", dir);
    h_start_retain(h_table_no_dm, path);
    h_cycle();
    assert_int_equal(param_in_force().generation, 1);
    save_edited(path, lengthen_l3, 0);
    h_finish();
    char text[2048];
    h_log = tmpfile();
    h_start_retain(h_table_no_dm, path);
    plc_test_read_log(h_log, text, sizeof text);
    h_log = NULL;
    if (!strstr(text, "warm restart: RETAIN variables restored"))
        fail_msg("the edited set was not restored: %s", text);
    h_cycles(3);
    ModelParamSet now = param_in_force();
    RobotParameter defaults;
    robot_param_default(&defaults);
    assert_int_equal(now.generation, 1);
    if (!(fabs(now.P.l3 - (defaults.l3 + 0.010)) < 1e-15))
        fail_msg("l3 in force %.17g, default %.17g", now.P.l3, defaults.l3);
    double zero[3] = {0, 0, 0}, p_restored[3], p_default[3];
    assert_int_equal(kin_forward(&now.P, zero, p_restored, NULL), KIN_OK);
    assert_int_equal(kin_forward(&defaults, zero, p_default, NULL), KIN_OK);
    /* Main1's home pose (FK of the zero angles) is the restored set's: a HOME move from away
     * ends on it. Main1 used to keep its init's home, the defaults' FK, 10 mm off. */
    h_motors_on(MODEL_FF_EXACT);
    assert_true(h_move(0.0, -0.75, 0.1, 50.0).accepted);
    h_until_state(STATE_MOVING, 1000);
    h_until_state(STATE_WAIT, 20000);
    assert_true(h_send((MainCommand){.code = CMD_HOME, .acc = 50.0}, 10).accepted);
    h_until_state(STATE_MOVING, 1000);
    h_until_state(STATE_WAIT, 20000);
    MainStatus st = h_status();
    double d_restored = 0, d_default = 0;
    for (int i = 0; i < 3; i++) {
        d_restored += (st.p_set[i] - p_restored[i]) * (st.p_set[i] - p_restored[i]);
        d_default += (st.p_set[i] - p_default[i]) * (st.p_set[i] - p_default[i]);
    }
    if (!(sqrt(d_restored) < 1e-9 && sqrt(d_default) > 1e-3))
        fail_msg("Main1's home p_set (%g, %g, %g) is %g m from the restored set's FK(0) and %g "
                 "m from the defaults'", st.p_set[0], st.p_set[1], st.p_set[2],
                 sqrt(d_restored), sqrt(d_default));
    h_finish();
    unlink(path);
    unlink_lock(dir);
    assert_int_equal(rmdir(dir), 0);
}

/* The abuse family: every field of the saved set, each set to its kind's bad values in turn
 * (NaN and infinity for all; 0 for a kind that must be > 0, -1 for one that must be >= 0,
 * 1e308 for offsets and angles), the checksum recomputed. The restore is a load: the set
 * comes back exactly when the validator accepts it, never a NaN or an infinity, and a
 * refused one leaves the defaults and its file aside. */
static int bad_field = -1, bad_kind_value = 0;

static double bad_value(RobotParamKind kind, int k)
{
    if (k == 0)
        return NAN;
    if (k == 1)
        return INFINITY;
    if (kind == PARAM_LENGTH || kind == PARAM_MASS || kind == PARAM_RATIO || kind == PARAM_SPEED)
        return 0.0;
    if (kind == PARAM_INERTIA || kind == PARAM_TORQUE)
        return -1.0;
    return 1e308;
}

static void set_bad_field(ModelParamSet *S, int k)
{
    const RobotParamField *f = &robot_param_fields[bad_field];
    double v = bad_value(f->kind, k);
    memcpy((char *)&S->P + f->offset, &v, sizeof v);
}

static void test_restore_every_field_bad(void **state)
{
    (void)state;
    static unsigned char good[1 << 16];
    char dir[] = "/tmp/main1_fieldsXXXXXX", path[64], aside[80];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/plc.retain", dir);
    snprintf(aside, sizeof aside, "%s.refused", path);
    RobotParameter defaults;
    robot_param_default(&defaults);
    int refused = 0, total = 0;
    for (bad_field = 0; bad_field < robot_param_field_count; bad_field++)
        for (bad_kind_value = 0; bad_kind_value < 3; bad_kind_value++) {
            h_start_retain(h_table_no_dm, path);
            ModelParamSet S = param_in_force();
            save_edited(path, set_bad_field, bad_kind_value);
            h_finish();
            set_bad_field(&S, bad_kind_value);
            char why[160];
            int valid = app_params_validate(&S.P, why, sizeof why) == 0;
            FILE *f = fopen(path, "rb");
            assert_non_null(f);
            (void)fread(good, 1, sizeof good, f);
            fclose(f);
            h_start_retain(h_table_no_dm, path);
            ModelParamSet now = param_in_force();
            const RobotParamField *fld = &robot_param_fields[bad_field];
            if (valid) {
                assert_memory_equal(&now.P, &S.P, sizeof S.P);
                assert_int_equal(access(aside, F_OK), -1);
            } else {
                if (memcmp(&now.P, &defaults, sizeof defaults) != 0 || access(aside, F_OK) != 0)
                    fail_msg("%s.%s = %g: refused by the validator (%s) but restored", fld->section,
                             fld->name, bad_value(fld->kind, bad_kind_value), why);
                refused++;
            }
            assert_true(bad_kind_value == 2 || !valid); /* NaN and inf: never a set */
            total++;
            h_finish();
            unlink(aside);
            unlink(path);
        }
    print_message("%d of %d bad RETAIN images refused (the others passed the validator)\n",
                  refused, total);
    unlink_lock(dir);
    assert_int_equal(rmdir(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_valid_set_applied),
        cmocka_unit_test(test_initial_after_set_with_dm),
        cmocka_unit_test(test_invalid_set_refused),
        cmocka_unit_test(test_only_at_rest_and_unchanged),
        cmocka_unit_test(test_retained),
        cmocka_unit_test(test_restore_refused_by_the_validator),
        cmocka_unit_test(test_restored_set_is_main1s_whatever_its_generation),
        cmocka_unit_test(test_restore_every_field_bad),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
