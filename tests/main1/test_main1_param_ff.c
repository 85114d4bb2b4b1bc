/* test_main1_param_ff.c -- the drive's parameter feed-forward (thesis Fig. 6.4, 9.5, 9.6.2):
 * the values Main1 computes from the parameter set (tasks/main/param_ff.h) against MODEL.md,
 * and the FF_SOURCE handshake writing them to the drives (Axis_0i, MC_BR_WriteParID, the
 * frame's parameter channel; the fake drives of main1_harness.h keep what they are given):
 * param writes them and is answered once every drive confirmed, dm / exact / none clear
 * them (6.2), a change while moving is refused and writes nothing, a drive that refuses or
 * does not answer gets the change refused with the old source and its values in force; a new
 * parameter set changes the values in the drives. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "robot/dynamics.h"
#include "robot/robot_param.h"
#include "tasks/main/param_ff.h"
#include "tests/main1/main1_harness.h"

/* MODEL.md's test vector (vectors/model-vectors.json, the independent implementation): the
 * motor torque of axes 1-3 at home at rest, N m. It matches to 1e-9 relative. */
#define HOME_TORQUE_NM (-0.13682917545109494)
#define G 9.81

/* |a - b| <= tol, else a failure naming both (this cmocka has no double assertion). */
#define near(a, b, tol) near_at((a), (b), (tol), #a, __LINE__)
static void near_at(double a, double b, double tol, const char *what, int line)
{
    if (!(fabs(a - b) <= tol))
        fail_msg("line %d: %s = %.17g, want %.17g (tol %g)", line, what, a, b, tol);
}

static void test_values_from_the_model(void **state)
{
    (void)state;
    RobotParameter P;
    ParamFf f;
    robot_param_default(&P);
    assert_int_equal(param_ff_compute(&P, &f), 0);
    double r = P.GearRatio;
    /* eq. 50's single arm: rotor plus the upper arm (Inertial4 + l4center^2 m_U) / r^2 */
    double j_arm = P.MotorInertia + P.GearInertia +
                   (P.Inertial4 + P.l4center * P.l4center * P.MassUpperarm) / (r * r);
    for (int i = 0; i < 3; i++) {
        /* torque_load: the whole robot's gravity torque at angle 0, lifting (negative); more
         * than the upper arm's own m_U g l4center / r (9.6.2's increase: the forearms, the
         * springs, the plate, the payload and the 4th axis hang on the elbows) */
        near(f.torque_load[i], HOME_TORQUE_NM, 1e-9 * fabs(HOME_TORQUE_NM));
        assert_true(-f.torque_load[i] > P.MassUpperarm * G * P.l4center / r);
        /* friction (MODEL.md / 9.2-9.3): Coulomb both ways, the first interval's slope */
        near(f.torque_pos[i], 0.170, 1e-12);
        near(f.torque_neg[i], -0.170, 1e-12);
        near(f.kv_torque[i], 0.155 / 200.0, 1e-15);
        /* inertia: what axis i alone accelerates at home, from the inverse dynamics (another
         * path through the model than the mass matrix param_ff uses): (tau(e_i) - tau(0)) / r
         * at 1 rad/s^2 arm side, i.e. r rad/s^2 at the motor; 1e-9 relative as the vectors */
        double z[4] = {0, 0, 0, 0}, e[4] = {0, 0, 0, 0}, t0[4], t1[4];
        e[i] = 1.0;
        assert_int_equal(dyn_inverse_dynamics(&P, z, z, z, 0, t0), DYN_OK);
        assert_int_equal(dyn_inverse_dynamics(&P, z, z, e, 0, t1), DYN_OK);
        double j = (t1[i] - t0[i]) / r;
        near(f.inertia[i], j, 1e-9 * j);
        assert_true(f.inertia[i] > j_arm);   /* the full robot's increase over the single arm */
    }
    /* axis 4: no gravity about the vertical, no friction model (MODEL.md: axes 1-3), its own
     * rotor at least */
    near(f.torque_load[3], 0.0, 1e-12);
    assert_true(f.kv_torque[3] == 0.0 && f.torque_pos[3] == 0.0 && f.torque_neg[3] == 0.0);
    assert_true(f.inertia[3] >= P.MotorInertiaAxis4 + P.GearInertiaAxis4);
    /* a new parameter set changes them: twice the Coulomb torque, twice torque_pos */
    P.FrictionCoulomb = 0.34;
    assert_int_equal(param_ff_compute(&P, &f), 0);
    near(f.torque_pos[0], 0.34, 1e-12);
}

static ParamFf defaults(void)
{
    RobotParameter P;
    ParamFf f;
    robot_param_default(&P);
    assert_int_equal(param_ff_compute(&P, &f), 0);
    return f;
}

/* The four Fig. 6.4 parameters in fake drive i equal the values of ff = param (on) or 0. */
static void expect_drive(int i, int on)
{
    ParamFf f = defaults();
    const FakeDrive *d = &H.drv[i];
    assert_true(d->par[DRIVE_PAR_FF_KV_TORQUE] == (on ? f.kv_torque[i] : 0.0));
    assert_true(d->par[DRIVE_PAR_FF_INERTIA] == (on ? f.inertia[i] : 0.0));
    assert_true(d->par[DRIVE_PAR_FF_TORQUE_POS] == (on ? f.torque_pos[i] : 0.0));
    assert_true(d->par[DRIVE_PAR_FF_TORQUE_NEG] == (on ? f.torque_neg[i] : 0.0));
}

static uint32_t writes(void)
{
    uint32_t n = 0;
    for (int i = 0; i < AXIS_COUNT; i++)
        n += H.drv[i].par_writes;
    return n;
}

static MainReply ff(int32_t source)
{
    /* 4 writes of 2 bus cycles each (the request out, the answer back) after one cycle for the
     * request to reach Axis_0i: 9 cycles; 40 leaves room without hiding a lost answer */
    return h_send((MainCommand){.code = CMD_FF_SOURCE, .ff = source, .switchspeed = 0.5}, 40);
}

static void test_switching_writes_and_clears(void **state)
{
    (void)state;
    h_start(h_table);
    h_motors_on(MODEL_FF_EXACT);
    uint32_t n0 = writes();
    for (int i = 0; i < AXIS_COUNT; i++)
        expect_drive(i, 0);   /* the start-up writes: the PLC owns the values, all 0 (6.2) */
    MainReply r = ff(MODEL_FF_PARAM);
    assert_true(r.accepted);
    /* answered once every drive has them in force, not before */
    for (int i = 0; i < AXIS_COUNT; i++) {
        expect_drive(i, 1);
        AxisState a = h_axis(i);
        assert_true(a.ff_synced);
        assert_int_equal(a.ff_error_id, 0);
        assert_true(a.ff_inertia == defaults().inertia[i]);
    }
    /* axes 1-3 get 4 new values, axis 4 only its inertia (no friction model: 0 stays 0) */
    assert_int_equal(writes() - n0, 3 * 4 + 1);
    MainStatus s = h_status();
    assert_int_equal(s.ff, MODEL_FF_PARAM);
    assert_int_equal(s.model, MODEL_PARAM);
    h_cycles(3);   /* torque_load: the gravity torque at angle 0, constant (9.5) */
    s = h_status();
    for (int i = 0; i < 3; i++)
        near(s.torque_ff[i], HOME_TORQUE_NM, 1e-9 * fabs(HOME_TORQUE_NM));

    /* the others clear them: torque_load from the models only */
    static const int32_t others[] = {MODEL_FF_EXACT, MODEL_FF_PARAM, MODEL_FF_DM,
                                     MODEL_FF_PARAM, MODEL_FF_NONE};
    for (size_t k = 0; k < sizeof others / sizeof others[0]; k++) {
        r = ff(others[k]);
        assert_true(r.accepted);
        for (int i = 0; i < AXIS_COUNT; i++)
            expect_drive(i, others[k] == MODEL_FF_PARAM);
    }
    /* none -> exact changes no drive value: answered at once, nothing written */
    n0 = writes();
    r = h_send((MainCommand){.code = CMD_FF_SOURCE, .ff = MODEL_FF_EXACT, .switchspeed = 0.5}, 1);
    assert_true(r.accepted);
    assert_int_equal(writes(), n0);
    h_finish();
}

/* Thesis 7: the feed-forward changes at rest only; the refusal writes nothing. */
static void test_refused_while_moving(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_motors_on(MODEL_FF_PARAM);
    assert_true(h_move(0.3, -0.8, 0.0, 160.0).accepted);
    h_until_state(STATE_MOVING, 1000);
    uint32_t n0 = writes();
    MainReply r = ff(MODEL_FF_NONE);
    assert_false(r.accepted);
    assert_string_equal(r.reason, "ff source: change it at rest only");
    h_cycles(10);
    assert_int_equal(writes(), n0);
    for (int i = 0; i < AXIS_COUNT; i++)
        expect_drive(i, 1);
    assert_int_equal(h_status().ff, MODEL_FF_PARAM);
    h_until_state(STATE_WAIT, 2000);
    assert_true(ff(MODEL_FF_NONE).accepted);   /* at rest again: accepted, cleared */
    for (int i = 0; i < AXIS_COUNT; i++)
        expect_drive(i, 0);
    h_finish();
}

/* A drive that refuses the values: the change is refused naming the axis, the old source
 * stays in force with its values (written back where they had changed), and moves go on. */
static void test_drive_refuses(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_motors_on(MODEL_FF_EXACT);
    H.drv[1].par_refuse = 1;
    MainReply r = ff(MODEL_FF_PARAM);
    assert_false(r.accepted);
    assert_string_equal(r.reason, "ff source: axis 2: drive refused the parameter write");
    assert_int_equal(h_status().ff, MODEL_FF_EXACT);
    H.drv[1].par_refuse = 0;
    h_cycles(20);
    for (int i = 0; i < AXIS_COUNT; i++) {
        expect_drive(i, 0);
        assert_true(h_axis(i).ff_synced);
    }
    r = h_move(-0.1, -0.75, 0.3, 80.0);
    assert_true(r.accepted);
    h_finish();
}

/* A drive that does not answer: retried every MC_PARID_TIMEOUT_S (50 ms), and the change is
 * refused after MAIN1_FF_WRITE_TIMEOUT_S (0.25 s) naming the axis;
 * while the drive's values are unknown no move starts (its feed-forward is not the one
 * chosen); once it answers again the old values are confirmed and moves are accepted. */
static void test_drive_silent(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_motors_on(MODEL_FF_NONE);
    H.drv[0].par_mute = 1;
    MainCommand c = {.counter = ++H.counter, .code = CMD_FF_SOURCE, .ff = MODEL_FF_PARAM};
    h_write_command(&c);
    h_cycles(600);   /* 0.24 s: under MAIN1_FF_WRITE_TIMEOUT_S, not answered yet */
    assert_int_not_equal(h_reply().ack_counter, H.counter);
    for (int k = 0; k < 50 && h_reply().ack_counter != H.counter; k++)
        h_cycle();
    MainReply r = h_reply();
    assert_int_equal(r.ack_counter, H.counter);
    assert_false(r.accepted);
    assert_string_equal(r.reason,
                        "ff source: axis 1: drive did not answer the parameter write in time");
    assert_int_equal(h_status().ff, MODEL_FF_NONE);
    r = h_move(-0.1, -0.75, 0.3, 80.0);
    assert_false(r.accepted);
    assert_string_equal(
        r.reason, "feed-forward: the drives' Fig. 6.4 parameters are not in force (FF_SOURCE)");
    assert_int_equal(h_status().state, STATE_WAIT);
    H.drv[0].par_mute = 0;
    assert_true(ff(MODEL_FF_NONE).accepted);   /* a new request: written and confirmed */
    for (int i = 0; i < AXIS_COUNT; i++)
        expect_drive(i, 0);
    assert_true(h_move(-0.1, -0.75, 0.3, 80.0).accepted);
    h_finish();
}

/* A new parameter set (PARAM_SET, at rest) while ff = param: its values go to the drives.
 * A 0.25 kg payload (MODEL.md's mismatch case) and a Coulomb torque of 0.2 N m: torque_pos /
 * neg follow the set, the inertia and the home torque grow with the payload (it hangs on the
 * elbows: both are the model's at home, as param_ff_compute gives them for that set). */
static void test_new_parameter_set(void **state)
{
    (void)state;
    h_start(h_table_no_dm);
    h_motors_on(MODEL_FF_PARAM);
    RobotParameter P;
    ParamFf f;
    robot_param_default(&P);
    P.MassLoad = 0.35;
    P.FrictionCoulomb = 0.2;
    assert_int_equal(param_ff_compute(&P, &f), 0);
    assert_true(f.inertia[0] > defaults().inertia[0]);
    assert_true(f.torque_load[0] < defaults().torque_load[0]);
    AppParamRequest rq = {.counter = ++H.param_counter, .P = P};
    PlcTx tx;
    assert_int_equal(plc_client_begin(H.rt, &tx), PLC_OK);
    assert_int_equal(plc_client_tx_write(&tx, H.pv_prq, &app_param_request_type, &rq), PLC_OK);
    assert_int_equal(plc_client_commit(&tx), PLC_OK);
    /* ParamCheck (class #8, 500 ms) answers within two of its cycles */
    MainReply r = h_send((MainCommand){.code = CMD_PARAM_SET}, 2600);
    assert_true(r.accepted);
    h_cycles(20);   /* up to 13 writes of 2 cycles, one at a time per axis: 8 cycles */
    for (int i = 0; i < 3; i++) {
        assert_true(H.drv[i].par[DRIVE_PAR_FF_TORQUE_POS] == 0.2);
        assert_true(H.drv[i].par[DRIVE_PAR_FF_TORQUE_NEG] == -0.2);
        assert_true(H.drv[i].par[DRIVE_PAR_FF_INERTIA] == f.inertia[i]);
        assert_true(h_axis(i).ff_synced);
    }
    h_cycles(3);
    near(h_status().torque_ff[0], f.torque_load[0], 1e-12);
    assert_true(h_move(-0.1, -0.75, 0.3, 80.0).accepted);
    h_finish();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_values_from_the_model),
        cmocka_unit_test(test_switching_writes_and_clears),
        cmocka_unit_test(test_refused_while_moving),
        cmocka_unit_test(test_drive_refuses),
        cmocka_unit_test(test_drive_silent),
        cmocka_unit_test(test_new_parameter_set),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
