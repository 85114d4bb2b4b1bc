/* test_main1_commands.c -- the command handshake of Main1 (every command answered exactly
 * once, with a refusal reason; a refused command moves nothing) and the model choice of
 * thesis 7.1/7.2: the table itself, then which source is in force in each state and speed
 * under the runtime with fake model programs (main1_harness.h), the torque of a dynamic
 * model aligned with the set position it was computed from (12.2), and a diverged model
 * falling back to the exact model with a message. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "tasks/delay_align.h"
#include "tasks/main/model_choice.h"
#include "tests/main1/main1_harness.h"

static void test_choice_table(void **state)
{
    (void)state;
    const double sw = 0.5;
    struct { int ff; MainState st; int home; double v; int ok; MainModel want; } rows[] = {
        /* 7.1: none at home, model 2 at rest away from home, model 1 for a move */
        {MODEL_FF_DM, STATE_WAIT, 1, 0.0, 1, MODEL_NONE},
        {MODEL_FF_DM, STATE_WAIT, 0, 0.0, 1, MODEL_DM2},
        {MODEL_FF_DM, STATE_CHECK_WORKSPACE, 1, 0.0, 1, MODEL_DM1},
        {MODEL_FF_DM, STATE_MOVING, 0, 0.0, 1, MODEL_DM1},
        {MODEL_FF_DM, STATE_STOPPING, 0, 0.0, 1, MODEL_DM1},
        /* 7.2: the jog speed against switchspeed */
        {MODEL_FF_DM, STATE_REF_CHANGE, 0, 0.6, 1, MODEL_DM1},
        {MODEL_FF_DM, STATE_JOGGING, 0, 0.6, 1, MODEL_DM1},
        {MODEL_FF_DM, STATE_JOGGING, 0, 0.5, 1, MODEL_DM2},
        {MODEL_FF_DM, STATE_JOGGING, 0, 0.2, 1, MODEL_DM2},
        /* a diverged or missing model: the exact model instead; none at home stays none */
        {MODEL_FF_DM, STATE_MOVING, 0, 0.0, 0, MODEL_EXACT},
        {MODEL_FF_DM, STATE_WAIT, 0, 0.0, 0, MODEL_EXACT},
        {MODEL_FF_DM, STATE_WAIT, 1, 0.0, 0, MODEL_NONE},
        /* the other sources regardless of state */
        {MODEL_FF_EXACT, STATE_WAIT, 1, 0.0, 1, MODEL_EXACT},
        {MODEL_FF_EXACT, STATE_MOVING, 0, 0.0, 1, MODEL_EXACT},
        {MODEL_FF_PARAM, STATE_JOGGING, 0, 0.6, 1, MODEL_PARAM},
        {MODEL_FF_NONE, STATE_MOVING, 0, 0.0, 1, MODEL_NONE},
    };
    for (size_t k = 0; k < sizeof rows / sizeof rows[0]; k++) {
        ModelChoiceIn in = {rows[k].ff, rows[k].st, rows[k].home, rows[k].v, sw, rows[k].ok};
        if (model_choice(&in) != rows[k].want)
            fail_msg("row %zu: got %d, want %d", k, model_choice(&in), rows[k].want);
    }
}

/* Every new counter answered exactly once; a command written again with the same counter is
 * not answered again; refusals carry their reason and move nothing. */
static void test_handshake(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_cycles(5);
    MainReply r = h_move(-0.1, -0.75, 0.3, 80.0);
    assert_false(r.accepted);
    assert_string_equal(r.reason, "motors off: MOTORS_ON first");
    assert_int_equal(r.answered, 1);
    r = h_code(99);
    assert_false(r.accepted);
    assert_string_equal(r.reason, "unknown command");
    assert_int_equal(r.answered, 2);
    r = h_send((MainCommand){.code = CMD_FF_SOURCE, .ff = 7}, 10);
    assert_string_equal(r.reason, "ff source: must be 0 none, 1 param, 2 dm or 3 exact");
    r = h_send((MainCommand){.code = CMD_FF_SOURCE, .ff = MODEL_FF_DM}, 10);
    assert_string_equal(r.reason, "ff source: the dynamic models (NeWmoving, NewDynamic) do not run");
    r = h_send((MainCommand){.code = CMD_FF_SOURCE, .ff = MODEL_FF_PARAM, .switchspeed = -1}, 10);
    assert_string_equal(r.reason, "ff source: switchspeed must be finite and >= 0");
    assert_int_equal(r.answered, 5);
    /* the same counter again: nothing new */
    MainCommand again = {.counter = H.counter, .code = CMD_MOTORS_ON};
    h_write_command(&again);
    h_cycles(20);
    r = h_reply();
    assert_int_equal(r.answered, 5);
    assert_false(h_status().motors_on);
    for (int i = 0; i < AXIS_COUNT; i++)
        assert_true(H.drv[i].pos == 0.0 && !h_axis(i).power_on);
    h_motors_on(MODEL_FF_PARAM);
    assert_int_equal(h_reply().answered, 7);
    assert_int_equal(h_status().ff, MODEL_FF_PARAM);
    assert_int_equal(h_status().model, MODEL_PARAM);
    h_finish();
}

static int32_t sp_model(void)
{
    ModelSetpoint sp;
    assert_int_equal(plc_client_read(H.rt, plc_client_find(H.rt, MODEL_PV_SETPOINT),
                                     &model_type_setpoint, &sp), 0);
    return sp.model;
}

/* 7.1/7.2 under the runtime: the source in force (Main1.status.model) and the model asked
 * to run (Main1.setpoint.model) in each state. */
static void test_model_choice_in_states(void **state)
{
    (void)state;
    h_start(h_table);
    h_motors_on(MODEL_FF_DM);   /* switchspeed 0.5 m/s */
    assert_int_equal(h_status().model, MODEL_NONE);   /* at home */
    assert_int_equal(sp_model(), MODEL_SEL_NONE);
    assert_true(h_move(-0.1, -0.75, 0.1, 80.0).accepted);
    assert_int_equal(h_status().model, MODEL_DM1);    /* model 1 started for the move */
    h_until_state(STATE_MOVING, 100);
    assert_int_equal(h_status().model, MODEL_DM1);
    assert_int_equal(sp_model(), MODEL_SEL_DM1);
    h_until_state(STATE_WAIT, 10000);
    assert_int_equal(h_status().model, MODEL_DM2);    /* at rest away from home */
    assert_int_equal(sp_model(), MODEL_SEL_DM2);
    assert_true(h_send((MainCommand){.code = CMD_JOG_LINE, .dir = {1, 0, 0}, .speed = 0.2,
                                     .acc = 2.0}, 10).accepted);
    h_cycles(10);
    assert_int_equal(h_status().state, STATE_JOGGING);
    assert_int_equal(h_status().model, MODEL_DM2);    /* 0.2 m/s <= switchspeed */
    assert_true(h_send((MainCommand){.code = CMD_JOG_SPEED, .speed = 0.6, .acc = 4.0}, 10).accepted);
    assert_int_equal(h_status().model, MODEL_DM1);    /* 0.6 m/s > switchspeed */
    h_cycles(1000);                                    /* 0.4 s: at 0.6 m/s */
    assert_true(h_code(CMD_STOP).accepted);
    /* Braking from 0.6 m/s at 4 m/s^2 (cubic: 0.225 s): the desired speed is 0, but model 1
     * keeps the ramp while the robot is faster than switchspeed. */
    h_cycles(20);
    assert_int_equal(h_status().state, STATE_JOGGING);
    assert_int_equal(h_status().model, MODEL_DM1);
    h_until_state(STATE_WAIT, 5000);
    assert_int_equal(h_status().model, MODEL_DM2);
    assert_true(h_send((MainCommand){.code = CMD_HOME, .acc = 50.0}, 10).accepted);
    h_until_state(STATE_WAIT, 10000);
    assert_int_equal(h_status().model, MODEL_NONE);   /* none at home: the set pose is home */
    /* Main1.status.at_home is the axes' own: they get the set values D cycles late (157 with
     * DynModel2 before the move, shrinking only at rest), then the drives' lag (50 cycles =
     * 20 tau) */
    for (int k = 0; k < 157 + 50 && !h_status().at_home; k++)
        h_cycle();
    assert_true(h_status().at_home);
    assert_int_equal(h_status().model, MODEL_NONE);
    h_finish();
}

/* 12.2: DynModel1's torque reaches the axes with the set position of the seq it was computed
 * from: the set position handed to the axes lags Main1's newest by D = ceil(3.2/0.4) + 1
 * class-#1 cycles (delay_align.h). */
static void test_dm_torque_aligned(void **state)
{
    (void)state;
    h_start(h_table);
    h_motors_on(MODEL_FF_DM);
    for (int k = 0; k < 2; k++) {
        H.dm_out[k].valid = 1;
        for (int i = 0; i < 4; i++)
            H.dm_out[k].tau[i] = (k + 1) * (i + 1) * 0.5;   /* N m: below the 8 N m limit */
    }
    assert_true(h_move(-0.1, -0.75, 0.1, 80.0).accepted);
    h_until_state(STATE_MOVING, 100);
    const int D = 9;
    assert_int_equal(delay_align_delay(3200000, 400000), D);
    double theta[64][4];
    for (int k = 0; k < 64; k++) {
        h_cycle();
        memcpy(theta[k], h_status().theta, sizeof theta[k]);
        if (k >= D + 2) {
            /* Axis_0i.state.s_set is what the axis handed to its drive this cycle */
            for (int i = 0; i < 3; i++)
                assert_true(fabs(h_axis(i).s_set - 22.0 * theta[k - D][i]) < 1e-12);
        }
    }
    MainStatus s = h_status();
    for (int i = 0; i < 4; i++)
        assert_true(s.torque_ff[i] == (i + 1) * 0.5);   /* DynModel1's torque, as published */
    h_finish();
}

/* 12.2 in tasks/tasks-class1.cfg's layout: both models in class #1 after Main1, so the
 * torque computed from seq s is there in the next cycle and D = 1, taken from where the table
 * put the model (its class, its published cycle), not the 9 cycles of class #3. Every fake
 * torque encodes the seq it was computed from: in each cycle the axes get the set position of
 * seq s (Main1's newest - 1) with the torque of that same seq s, never an older one. */
static void test_dm_torque_aligned_class1_layout(void **state)
{
    (void)state;
    h_start(h_table_class1);
    h_motors_on(MODEL_FF_DM);
    H.dm_tau_per_seq = 1e-4;   /* N m per seq: < 2 N m over this test's < 5000 seqs */
    H.dm_out[0].valid = H.dm_out[1].valid = 1;
    int pv_sp = plc_client_find(H.rt, MODEL_PV_SETPOINT);
    assert_true(pv_sp >= 0);
    assert_true(h_move(-0.1, -0.75, 0.1, 80.0).accepted);
    h_until_state(STATE_MOVING, 100);
    const int D = 1;
    double theta[64][4];
    for (int k = 0; k < 64; k++) {
        h_cycle();
        ModelSetpoint sp;
        assert_int_equal(plc_client_read(H.rt, pv_sp, &model_type_setpoint, &sp), 0);
        MainStatus s = h_status();
        memcpy(theta[k], s.theta, sizeof theta[k]);
        assert_int_equal(s.state, STATE_MOVING);
        assert_true(s.model == MODEL_DM1 || s.model == MODEL_DM2);
        if (k < D + 2)
            continue;
        for (int i = 0; i < 3; i++)   /* the set position of seq newest - D ... */
            assert_true(fabs(h_axis(i).s_set - 22.0 * theta[k - D][i]) < 1e-12);
        for (int i = 0; i < 4; i++)   /* ... with the torque computed from that seq */
            assert_true(s.torque_ff[i] == (i + 1) * 1e-4 * (double)(sp.seq - D));
    }
    h_finish();
}

static uint32_t sp_epoch(void)
{
    ModelSetpoint sp;
    assert_int_equal(plc_client_read(H.rt, plc_client_find(H.rt, MODEL_PV_SETPOINT),
                                     &model_type_setpoint, &sp), 0);
    return sp.model_epoch;
}

/* DynModel1 diverges during a move: the exact model takes over at once, the error list says
 * so, the move goes on (no stop). */
static void test_divergence_fallback(void **state)
{
    (void)state;
    h_start(h_table);
    h_motors_on(MODEL_FF_DM);
    H.dm_out[0].valid = 1;
    assert_true(h_move(-0.1, -0.75, 0.1, 80.0).accepted);
    h_until_state(STATE_MOVING, 100);
    h_cycles(20);
    assert_int_equal(h_status().model, MODEL_DM1);
    H.dm_out[0].diverged = 1;
    H.dm_out[0].valid = 0;
    H.dm_out[0].model_epoch = sp_epoch();   /* the run in force, as model_runner tags it */
    h_cycles(10);   /* class #3 publishes within 8 cycles */
    MainStatus s = h_status();
    assert_int_equal(s.model, MODEL_EXACT);
    assert_int_equal(s.state, STATE_MOVING);
    ErrorList l = h_errors();
    assert_true(l.count >= 1);
    assert_string_equal(l.entry[0].source, "NeWmoving");
    assert_int_equal(l.entry[0].code, ERR_CODE_DIVERGED);
    assert_false(l.entry[0].stops);
    h_until_state(STATE_WAIT, 10000);
    assert_false(h_status().error);
    h_finish();
}

/* A divergence is no stop and no permanent loss of the model (issue 9 item 4, 8.2): while
 * the 7.1/7.2 table still wants DynModel1 the exact model stands in (the model's flag stays
 * set: an idle model keeps its last output); once the table's choice changes, the model is
 * selected again under a new epoch, and the stale flag of the ended run does not keep it
 * out. Soak seeds 101/102 (tests/soak/README.md, finding 7): before, the first divergence
 * stopped the axes; and a diverged DynModel1 was never selected again. */
static void test_divergence_model_selected_again(void **state)
{
    (void)state;
    h_start(h_table);
    h_motors_on(MODEL_FF_DM);
    H.dm_out[0].valid = 1;
    H.dm_out[1].valid = 1;
    assert_true(h_move(-0.1, -0.75, 0.1, 80.0).accepted);
    h_until_state(STATE_MOVING, 100);
    h_cycles(20);
    assert_int_equal(h_status().model, MODEL_DM1);
    uint32_t e_dm1 = sp_epoch();
    H.dm_out[0].diverged = 1;                /* the run of epoch e_dm1 diverged */
    H.dm_out[0].valid = 0;
    H.dm_out[0].model_epoch = e_dm1;
    h_cycles(10);
    assert_int_equal(h_status().model, MODEL_EXACT);
    assert_int_equal(sp_model(), MODEL_SEL_NONE);
    h_cycles(50);                            /* still moving: DynModel1 stays out */
    assert_int_equal(h_status().state, STATE_MOVING);
    assert_int_equal(h_status().model, MODEL_EXACT);
    h_until_state(STATE_WAIT, 10000);
    assert_false(h_status().error);
    h_cycles(2);
    assert_int_equal(h_status().model, MODEL_DM2);   /* the table's choice changed */
    /* the next move: DynModel1 again, its old output (diverged, epoch e_dm1) is stale */
    assert_true(h_move(-0.1, -0.8, 0.05, 80.0).accepted);
    h_until_state(STATE_MOVING, 100);
    h_cycles(5);
    assert_int_equal(h_status().model, MODEL_DM1);
    assert_int_equal(sp_model(), MODEL_SEL_DM1);
    assert_true(sp_epoch() > e_dm1);
    h_until_state(STATE_WAIT, 10000);
    assert_false(h_status().error);
    h_finish();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_choice_table),
        cmocka_unit_test(test_handshake),
        cmocka_unit_test(test_model_choice_in_states),
        cmocka_unit_test(test_dm_torque_aligned),
        cmocka_unit_test(test_dm_torque_aligned_class1_layout),
        cmocka_unit_test(test_divergence_fallback),
        cmocka_unit_test(test_divergence_model_selected_again),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
