/* test_model_programs.c -- Jacobian1, Initial, NeWmoving and NewDynamic under the emulated
 * runtime (classes #1, #3, #5 of Figure 8.1) fed by a stand-in Main1 publishing a MODEL.md
 * reference move: one seq per model step, DynModel1's torque error against the exact model,
 * DynModel2's static torques at rest, the hand-over at a switch, DIVERGED zeroing the torques,
 * Initial after a parameter change, and the delay alignment of 12.2 for every source. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>

#include "tests/models/model_harness.h"

static double exact_at(const RobotParameter *P, const ModelSetpoint *sp, int i)
{
    double tau[4];
    assert_int_equal(dyn_inverse_dynamics(P, sp->theta, sp->dtheta, sp->ddtheta, 0, tau), DYN_OK);
    return tau[i];
}

/* Every DynModel1 step used the set values of exactly one seq: replaying the library's
 * dynmodel (first step projected, as the program does) on the recorded set values of the
 * seqs NeWmoving reported reproduces its torques bit for bit; a mixed snapshot would not. */
static void replay_dm1(uint64_t from, uint64_t to)
{
    DynModelConfig c;
    DynModelState st;
    DynModelOutput o;
    uint64_t last = 0;
    int first = 1, steps = 0;
    dynmodel_config_default(&c, 3.2e-3);
    for (uint64_t k = from; k <= to; k++) {
        const ModelOutput *m = &h_rec[k].dm1;
        if (!m->valid || m->seq == last)
            continue;
        const ModelSetpoint *sp = &h_rec[m->seq].sp;
        assert_int_equal(sp->seq, m->seq);
        if (first) {
            const ModelInitialOutput *in = &h_rec[k].init;
            memset(&st, 0, sizeof st);
            memcpy(st.p, in->p, sizeof st.p);
            memcpy(st.dp, in->dp, sizeof st.dp);
            memcpy(st.lambda, in->lambda, sizeof st.lambda);
            st.initialised = 1;
            assert_int_equal(dynmodel2_cycle(&h_P, &c, &st, sp->theta, sp->dtheta, sp->ddtheta, &o),
                             DYNMODEL_OK);
            first = 0;
        } else {
            assert_int_equal(m->seq - last, 8);   /* one step per 3.2 ms class-#3 cycle */
            assert_int_equal(dynmodel1_cycle(&h_P, &c, &st, sp->theta, sp->dtheta, sp->ddtheta, &o),
                             DYNMODEL_OK);
        }
        for (int i = 0; i < 4; i++)
            assert_true(o.tau[i] == m->tau[i]);
        last = m->seq;
        steps++;
    }
    assert_true(steps > 50);
}

/* The 80 m/s² move with DynModel1 from home: consistent snapshots, Jacobian1's rates, the
 * torque error against the exact model at the aligned time within tests/dynmodel's 3.2 ms
 * figure (< 2 % of the peak torque), and the alignment: what reaches the axis request in
 * one cycle is the set position of seq s with the torque computed from seq s, or from the
 * model's previous sample (held at most 7 cycles). */
static void test_dm1_move_aligned(void **state)
{
    (void)state;
    HScenario sc = {DYN_MOVE_PTP80, 0.05, 0, {MODEL_SEL_DM1, MODEL_SEL_DM1}, 0.0, 0.0, 0.0};
    uint64_t n;
    robot_param_default(&h_P);
    assert_int_equal(dynmodel_move_init(&h_mv, DYN_MOVE_PTP80, &h_P, 0.0), 0);
    n = (uint64_t)((0.05 + h_mv.t_end) / 4e-4);
    assert_true(n < H_MAXC);
    h_run(&sc, n);
    assert_int_equal(h_cycles, n);
    /* Jacobian1 completed every seq: rates valid */
    for (uint64_t k = 1; k <= n; k++)
        assert_int_equal(h_rec[k].sp.rates_valid, 1);
    replay_dm1(1, n);
    assert_int_equal(h_rec[n].dm1.started_from, MODEL_START_INITIAL);

    double peak = 0, err_al = 0, err_naive = 0;
    int aligned = 0;
    for (uint64_t k = 20; k <= n; k++) {
        const DelayAlignOut *o = &h_rec[k].out[0];
        const ModelSetpoint *sent = &h_rec[o->seq].sp;
        assert_int_equal(o->delay, 9);       /* delay_align_delay(3.2 ms, 0.4 ms) */
        for (int i = 0; i < 4; i++)
            assert_true(o->theta[i] == sent->theta[i]);   /* the set position of seq o->seq */
        assert_true(o->tau_seq > 0 && o->tau_age <= 7);
        if (o->tau_age == 0)
            aligned++;
        for (int i = 0; i < 4; i++) {
            double ex = exact_at(&h_P, &h_rec[o->tau_seq].sp, i);
            peak = fmax(peak, fabs(ex));
            err_al = fmax(err_al, fabs(o->tau[i] - ex));
            if (h_rec[k].dm1.valid) /* naive: the newest torque with this cycle's set values */
                err_naive = fmax(err_naive, fabs(h_rec[k].dm1.tau[i] - exact_at(&h_P, &h_rec[k].sp, i)));
        }
    }
    print_message("dm1: aligned error %.4g N m, naive (newest torque now) %.4g N m, peak %.3g N m, "
                  "%d exactly aligned cycles\n", err_al, err_naive, peak, aligned);
    assert_true(aligned >= (int)(n - 20) / 8 - 1);   /* every 8th cycle: the model's sample */
    assert_true(err_al < 0.02 * peak);               /* tests/dynmodel: < 2 % of peak at 3.2 ms */
    assert_true(err_naive > 2.0 * err_al);           /* the delay's error, removed by the alignment */
}

/* The exact model in class #1 from the previous cycle's set values: delay 1, the torque
 * sent with each set position is exactly the exact model's at that set position. */
static void test_exact_aligned(void **state)
{
    (void)state;
    HScenario sc = {DYN_MOVE_PTP100, 0.02, 0, {MODEL_SEL_NONE, MODEL_SEL_NONE}, 0.0, 0.0, 0.0};
    uint64_t n = 600;
    h_run(&sc, n);
    for (uint64_t k = 3; k <= n; k++) {
        const DelayAlignOut *o = &h_rec[k].out[2];
        assert_int_equal(o->delay, 1);
        assert_int_equal(o->tau_seq, o->seq);
        for (int i = 0; i < 4; i++)
            assert_true(o->tau[i] == exact_at(&h_P, &h_rec[o->seq].sp, i));
        assert_int_equal(h_rec[k].dm1.active, 0);   /* not selected: idle, no torques */
        assert_int_equal(h_rec[k].dm1.valid, 0);
    }
}

/* DynModel2 at rest away from home (the 80 m/s² target) holds the static torques (the exact
 * model at θ̇ = θ̈ = 0) to rounding: its projection converges below CONTOL = 1e-10 m² and the
 * static equilibrium is the same equations (1e-9 N m: rounding of torques ~1 N m with a
 * few hundred operations). Class #5 alignment: delay 157, the torque of seq s with seq s. */
static void test_dm2_rest_static_torques(void **state)
{
    (void)state;
    HScenario sc = {DYN_MOVE_PTP80, 0.0, 1, {MODEL_SEL_DM2, MODEL_SEL_DM2}, 0.0, 0.0, 0.0};
    uint64_t n = 1500;   /* 0.6 s: 9 NewDynamic cycles */
    h_run(&sc, n);
    int steps = 0;
    for (uint64_t k = 200; k <= n; k++) {
        const ModelOutput *m = &h_rec[k].dm2;
        assert_int_equal(m->valid, 1);
        for (int i = 0; i < 4; i++)
            assert_close(m->tau[i], exact_at(&h_P, &h_rec[m->seq].sp, i), 1e-9);
        const DelayAlignOut *o = &h_rec[k].out[1];
        assert_int_equal(o->delay, 157);
        if (o->tau_age == 0)
            steps++;
        assert_true(o->tau_age < 156);
    }
    assert_true(steps >= 7);
    assert_true(fabs(exact_at(&h_P, &h_rec[n].sp, 0)) > 0.1);  /* away from home: a real torque */
}

/* DynModel2 in class #5 along the 80 m/s² move (the thesis keeps it for slow motion; here it
 * shows the 62.4 ms alignment in motion). Its projection leaves |Φ| at the published residual
 * (below CONTOL, or above it with NOT_CONVERGED after CONITER = 3 iterations of a 62.4 ms
 * Euler guess), a plate position error of about |Φ| / (2 l3), and torques move by at most
 * ~100 N m per m of plate position (tests/dynmodel/test_dynmodel2), so each sample's torque
 * is the exact model's within 1e-8 + 100 |Φ| / (2 l3) N m: the model's own error. The torque
 * sent with each set position, against the exact model at the torque's own seq, stays in that
 * bound; the same torque taken as the current one is off by the motion over 157 cycles. A
 * NOT_CONVERGED is raised once, as a warning. */
static void test_dm2_move_aligned(void **state)
{
    (void)state;
    robot_param_default(&h_P);
    assert_int_equal(dynmodel_move_init(&h_mv, DYN_MOVE_PTP80, &h_P, 0.0), 0);
    HScenario sc = {DYN_MOVE_PTP80, 0.1, 0, {MODEL_SEL_DM2, MODEL_SEL_DM2}, 0.0, 0.0, 0.0};
    uint64_t n = (uint64_t)((0.1 + h_mv.t_end + 0.1) / 4e-4);
    assert_true(n < H_MAXC);
    h_run(&sc, n);
    static double bound_by_seq[H_MAXC + 1];
    double err_al = 0.0, err_naive = 0.0, res_max = 0.0;
    int moving_samples = 0;
    for (uint64_t k = 1; k <= n; k++) {
        const ModelOutput *m = &h_rec[k].dm2;
        if (m->valid && m->seq <= H_MAXC) {
            bound_by_seq[m->seq] = 1e-8 + 100.0 * m->residual / (2.0 * h_P.l3);
            res_max = fmax(res_max, m->residual);
        }
    }
    for (uint64_t k = 200; k <= n; k++) {
        const DelayAlignOut *o = &h_rec[k].out[1];
        assert_int_equal(o->delay, 157);
        assert_true(o->tau_seq > 0 && o->tau_age < 157);
        const ModelSetpoint *ts = &h_rec[o->tau_seq].sp;
        if (o->tau_age == 0 && !ts->at_rest)
            moving_samples++;
        for (int i = 0; i < 4; i++) {
            double e = fabs(o->tau[i] - exact_at(&h_P, ts, i));
            assert_true(e <= bound_by_seq[o->tau_seq]);
            err_al = fmax(err_al, e);
            if (h_rec[k].dm2.valid)
                err_naive = fmax(err_naive,
                                 fabs(h_rec[k].dm2.tau[i] - exact_at(&h_P, &h_rec[k].sp, i)));
        }
    }
    print_message("dm2: aligned error %.3g N m (max |Phi| %.3g m^2), naive %.3g N m, %d samples "
                  "in motion\n", err_al, res_max, err_naive, moving_samples);
    assert_true(moving_samples >= 2);
    assert_true(err_naive > 0.1);   /* 62.4 ms of an 80 m/s² move: a torque of another instant */
    int warned = 0;
    for (int i = 0; i < h_nfail; i++)
        if (strcmp(h_fail[i].program, "NewDynamic") == 0 &&
            h_fail[i].status == DYNMODEL_NOT_CONVERGED) {
            assert_int_equal(h_fail[i].severity, PLC_FAIL_WARNING);
            warned++;
        }
    assert_int_equal(warned, res_max >= DYNMODEL_DEFAULT_CONTOL ? 1 : 0);
}

/* Switching at rest from DynModel2 to DynModel1 hands DynModel2's p, ṗ, λ over (8.2): the
 * first DynModel1 torques continue DynModel2's without a jump (both are the static torques
 * of the same consistent state: 1e-9 N m, as above). */
static void test_switch_handover_no_jump(void **state)
{
    (void)state;
    HScenario sc = {DYN_MOVE_PTP80, 0.0, 1, {MODEL_SEL_DM2, MODEL_SEL_DM1}, 0.2, 0.0, 0.0};
    uint64_t n = 800;
    h_run(&sc, n);
    uint64_t k;
    for (k = 1; k <= n && !h_rec[k].dm1.valid; k++)
        ;
    assert_true(k <= n);
    assert_int_equal(h_rec[k].dm1.started_from, MODEL_START_HANDOVER);
    assert_int_equal(h_rec[n].dm2.active, 0);   /* DynModel2 idles at its next cycle */
    /* the last torque DynModel2 published (seen before the switch) */
    uint64_t j = (uint64_t)(0.2 / 4e-4);
    for (int i = 0; i < 4; i++)
        assert_close(h_rec[k].dm1.tau[i], h_rec[j].dm2.tau[i], 1e-9);
    /* and the aligned torque stream of the dm1 aligner never jumps either after the start */
    for (uint64_t q = k + 20; q <= n; q++)
        for (int i = 0; i < 4; i++)
            assert_close(h_rec[q].dm1.tau[i], h_rec[j].dm2.tau[i], 1e-9);
}

/* At the end of the 80 m/s² move (at rest at the target) DynModel1 hands over to DynModel2:
 * DynModel2 starts from DynModel1's p, ṗ, λ, projects them onto the constraints and gives the
 * static torques; the step from DynModel1's last torque is DynModel1's own error there,
 * bounded like its error along the move (< 2 % of the peak torque, tests/dynmodel). */
static void test_switch_after_move_to_dm2(void **state)
{
    (void)state;
    robot_param_default(&h_P);
    assert_int_equal(dynmodel_move_init(&h_mv, DYN_MOVE_PTP80, &h_P, 0.0), 0);
    double t_sw = 0.05 + h_mv.t_move + 0.02;
    HScenario sc = {DYN_MOVE_PTP80, 0.05, 0, {MODEL_SEL_DM1, MODEL_SEL_DM2}, t_sw, 0.0, 0.0};
    uint64_t n = (uint64_t)((t_sw + 0.15) / 4e-4);
    assert_true(n < H_MAXC);
    h_run(&sc, n);
    uint64_t k, j = (uint64_t)(t_sw / 4e-4);
    for (k = j; k <= n && !(h_rec[k].dm2.valid && h_rec[k].dm2.seq > j); k++)
        ;
    assert_true(k <= n);
    const ModelOutput *m2 = &h_rec[k].dm2, *m1 = &h_rec[j].dm1;
    assert_int_equal(m2->started_from, MODEL_START_HANDOVER);
    assert_true(m1->valid);
    double peak = 0.0;
    for (uint64_t q = 1; q <= n; q++)
        for (int i = 0; i < 4; i++)
            peak = fmax(peak, fabs(exact_at(&h_P, &h_rec[q].sp, i)));
    for (int i = 0; i < 4; i++) {
        assert_close(m2->tau[i], exact_at(&h_P, &h_rec[m2->seq].sp, i), 1e-9);
        assert_true(fabs(m2->tau[i] - m1->tau[i]) < 0.02 * peak);
    }
    print_message("dm1 -> dm2 after the move: step %.3g N m (peak %.3g N m)\n",
                  fabs(m2->tau[0] - m1->tau[0]), peak);
}

/* A set value that jumps (0.3 rad on axis 1) leaves DynModel1's state off the constraints:
 * DIVERGED is published with zero torques, valid = 0, the sticky flag, and raised once on
 * the failure channel as a WARNING with the status and a message. */
static void test_diverged_zeroes_torques(void **state)
{
    (void)state;
    HScenario sc = {DYN_MOVE_PTP80, 0.0, 1, {MODEL_SEL_DM1, MODEL_SEL_DM1}, 0.0, 0.1, 0.0};
    uint64_t n = 400;
    h_run(&sc, n);
    const ModelOutput *m = &h_rec[n].dm1;
    assert_int_equal(m->status, DYNMODEL_DIVERGED);
    assert_int_equal(m->valid, 0);
    assert_int_equal(m->diverged, 1);
    for (int i = 0; i < 4; i++)
        assert_true(m->tau[i] == 0.0);
    assert_true(h_rec[200].dm1.valid);   /* before the jump it ran */
    int found = 0;
    for (int i = 0; i < h_nfail; i++)
        if (strcmp(h_fail[i].program, "NeWmoving") == 0) {
            found++;
            assert_int_equal(h_fail[i].status, DYNMODEL_DIVERGED);
            /* a warning, not a stop: Main1 falls back to the exact model (issue 9 item 4) */
            assert_int_equal(h_fail[i].severity, PLC_FAIL_WARNING);
            assert_non_null(strstr(h_fail[i].msg, "DIVERGED") ? h_fail[i].msg
                                : strstr(h_fail[i].msg, "diverged"));
        }
    assert_int_equal(found, 1);   /* once, not every cycle */
}

/* A parameter change at rest (0.25 kg payload, generation 2): Main1 requests Initial, Initial
 * answers with the new set's static torques, DynModel2 restarts from it and holds the new
 * static torques (1e-9 N m). */
static void test_initial_after_param_change(void **state)
{
    (void)state;
    HScenario sc = {DYN_MOVE_PTP80, 0.0, 1, {MODEL_SEL_DM2, MODEL_SEL_DM2}, 0.0, 0.0, 0.2};
    uint64_t n = 1200;
    h_run(&sc, n);
    const ModelInitialOutput *in = &h_rec[n].init;
    assert_int_equal(in->count, 2);
    assert_int_equal(in->param_generation, 2);
    assert_int_equal(in->status, DYNMODEL_OK);
    for (int i = 0; i < 4; i++)
        assert_close(in->tau[i], exact_at(&h_P2, &h_rec[n].sp, i), 1e-9);
    const ModelOutput *m = &h_rec[n].dm2;
    assert_int_equal(m->param_generation, 2);
    assert_int_equal(m->started_from, MODEL_START_INITIAL);
    for (int i = 0; i < 4; i++)
        assert_close(m->tau[i], exact_at(&h_P2, &h_rec[m->seq].sp, i), 1e-9);
    /* the payload shows: axis 1's static torque changed by more than rounding */
    assert_true(fabs(exact_at(&h_P2, &h_rec[n].sp, 0) - exact_at(&h_P, &h_rec[n].sp, 0)) > 1e-3);
}

/* Without Main1 (a table that stubs it, `plc run --stub-missing`) the model programs start,
 * declare their outputs and idle: no torques, nothing raised. With a Main1.setpoint of
 * another type the start is refused (init fails) rather than reading a wrong layout. */
static int bad_main1_init(PlcContext *ctx, void *u)
{
    (void)u;
    if (plc_pv_declare_typed(ctx, MODEL_PV_PARAM, &model_type_param_set, NULL, 0, NULL) < 0)
        return -1;
    return plc_pv_declare(ctx, MODEL_PV_SETPOINT, 0.0) < 0;  /* LREAL, not ModelSetpoint */
}

static void test_without_main1_idle_and_wrong_type_refused(void **state)
{
    (void)state;
    PlcConfig cfg;
    char err[512];
    static const char *table =
        "[system]\ncost_model = fixed\ncost = 10 us\n"
        "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\nprograms = Main1, Jacobian1, Initial\n"
        "[class 3]\ncycle = 3.2 ms\ntolerance = 3.2 ms\nprograms = NeWmoving\n"
        "[class 5]\ncycle = 62.4 ms\ntolerance = 62.4 ms\nprograms = NewDynamic\n";
    plc_registry_clear();
    assert_int_equal(model_programs_register(), PLC_OK);
    PlcRuntime *rt = plc_test_start(&cfg, table, 1, 1);   /* Main1 stubbed */
    PlcRunLimits lim = {400, 0, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), 0);
    int h = plc_pv_find(&rt->ctx[0], MODEL_PV_DM1);
    assert_true(h >= 0);
    ModelOutput o;
    assert_int_equal(plc_pv_get(&rt->ctx[0], h, &model_type_output, &o), 0);
    assert_int_equal(o.active, 0);
    assert_int_equal(o.valid, 0);
    assert_int_equal(o.seq, 0);
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);

    plc_registry_clear();
    PlcProgram m1 = {"Main1", bad_main1_init, NULL, NULL, NULL};
    assert_int_equal(plc_register_program(&m1), PLC_OK);
    assert_int_equal(model_programs_register(), PLC_OK);
    rt = plc_test_create(&cfg, table, 1, 0);
    assert_int_equal(plc_runtime_init(rt, err, sizeof err), -1);
    assert_non_null(strstr(err, "Jacobian1"));
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dm1_move_aligned),
        cmocka_unit_test(test_exact_aligned),
        cmocka_unit_test(test_dm2_rest_static_torques),
        cmocka_unit_test(test_dm2_move_aligned),
        cmocka_unit_test(test_switch_handover_no_jump),
        cmocka_unit_test(test_switch_after_move_to_dm2),
        cmocka_unit_test(test_diverged_zeroes_torques),
        cmocka_unit_test(test_initial_after_param_change),
        cmocka_unit_test(test_without_main1_idle_and_wrong_type_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
