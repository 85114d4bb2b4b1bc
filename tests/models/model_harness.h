/* model_harness.h -- the model programs under the emulated runtime: a stand-in Main1 in
 * class #1 that publishes Main1.setpoint from a MODEL.md reference move (plate path and θ4 of
 * tests/support/dynmodel_moves.h, θ̇1..3, θ̈1..3 left to Jacobian1), Main1.param and
 * Initial.request as a scenario says, and a Sink after them that records every set value
 * by seq, the model outputs it sees, and what three delay aligners (dm1, dm2, exact) send. */
#ifndef MODEL_HARNESS_H
#define MODEL_HARNESS_H

#include <math.h>
#include <string.h>

#include "plc_runtime/plc_runtime.h"
#include "plc_runtime/plc_emulate.h"
#include "tests/plc_runtime/plc_test.h"
#include "robot/dynamics.h"
#include "robot/dynmodel.h"
#include "robot/path.h"
#include "tasks/delay_align.h"
#include "tasks/model_interface.h"
#include "tasks/model_programs.h"
#include "tests/dynamics/tolerance.h"
#include "tests/support/dynmodel_moves.h"

#define H_MAXC 6000          /* class-#1 cycles recorded (2.4 s) */
#define H_T1_NS 400000LL

typedef struct HScenario {
    DynMoveId move;          /* the move (DYN_MOVE_REST: hold its start) */
    double t_move_s;         /* s: the move starts here (rest at its start before) */
    int hold_end;            /* 1: from the start hold the move's end pose instead */
    int model[2];            /* ModelSelect before / from t_switch_s */
    double t_switch_s;
    double t_jump_s;         /* > 0: the set θ jumps by 0.3 rad here (divergence) */
    double t_param_s;        /* > 0: a 0.25 kg payload is applied here (generation 2) */
} HScenario;

typedef struct HRecord {     /* per class-#1 cycle k (seq = k) */
    ModelSetpoint sp;        /* the completed set values of seq k (after Jacobian1) */
    ModelOutput dm1, dm2;    /* the outputs class #1 saw at cycle k */
    ModelInitialOutput init;
    DelayAlignOut out[3];    /* sent by the aligners: 0 dm1, 1 dm2, 2 exact */
} HRecord;

static HScenario h_sc;
static HRecord h_rec[H_MAXC + 1];
static uint64_t h_cycles;
static DynMove h_mv;
static RobotParameter h_P, h_P2;
static ModelParamSet *h_param;
static ModelSetpoint *h_sp;
static ModelInitialRequest *h_rq;
static DelayAlign h_al[3];
static PlcFailure h_fail[8];
static int h_nfail;

static void h_joint(double t, ModelSetpoint *sp)
{
    double th[4], dth[4], ddth[4];
    PathSample ps;
    double tm = h_sc.hold_end ? h_mv.t_end : (t < h_sc.t_move_s ? 0.0 : t - h_sc.t_move_s);
    if (tm > h_mv.t_end)
        tm = h_mv.t_end;
    assert_int_equal(dynmodel_move_joint(&h_mv, tm, th, dth, ddth), 0);
    assert_int_equal(path_eval(&h_mv.seg, tm, &ps), PATH_OK);
    int rest = h_sc.hold_end || t < h_sc.t_move_s || tm >= h_mv.t_move;
    memcpy(sp->theta, th, sizeof th);
    memcpy(sp->p, ps.p, sizeof ps.p);
    memcpy(sp->dp, ps.v, sizeof ps.v);
    memcpy(sp->ddp, ps.a, sizeof ps.a);
    memset(sp->dtheta, 0, sizeof sp->dtheta);
    memset(sp->ddtheta, 0, sizeof sp->ddtheta);
    sp->dtheta[3] = dth[3];         /* the 4th axis: joint space, Main1's own */
    sp->ddtheta[3] = ddth[3];
    if (rest) {                     /* at rest the path's rates are exactly zero */
        memset(sp->dp, 0, sizeof sp->dp);
        memset(sp->ddp, 0, sizeof sp->ddp);
        sp->dtheta[3] = sp->ddtheta[3] = 0.0;
    }
    sp->at_rest = (uint8_t)rest;
}

static int main1_init(PlcContext *ctx, void *u)
{
    void *w;
    (void)u;
    ModelParamSet ps0;
    memset(&ps0, 0, sizeof ps0);
    ps0.generation = 1;
    ps0.P = h_P;
    int a = plc_pv_declare_typed(ctx, MODEL_PV_PARAM, &model_type_param_set, NULL, 0, &ps0);
    int b = plc_pv_declare_typed(ctx, MODEL_PV_SETPOINT, &model_type_setpoint, NULL, 0, NULL);
    int c = plc_pv_declare_typed(ctx, MODEL_PV_INITIAL_REQUEST, &model_type_initial_request, NULL,
                                 0, NULL);
    if (a < 0 || b < 0 || c < 0)
        return -1;
    plc_pv_edit(ctx, a, &model_type_param_set, &w), h_param = w;
    plc_pv_edit(ctx, b, &model_type_setpoint, &w), h_sp = w;
    plc_pv_edit(ctx, c, &model_type_initial_request, &w), h_rq = w;
    return 0;
}

static void main1_cyclic(PlcContext *ctx, void *u)
{
    (void)u;
    double t = (double)plc_cycle_start_ns(ctx) * 1e-9;
    ModelSetpoint *sp = h_sp;
    int model = t < h_sc.t_switch_s ? h_sc.model[0] : h_sc.model[1];
    if (h_sc.t_param_s > 0 && t >= h_sc.t_param_s && h_param->generation == 1) {
        h_param->P = h_P2;          /* applied at rest, between cycles, as a whole */
        h_param->generation = 2;
    }
    h_joint(t, sp);
    if (h_sc.t_jump_s > 0 && t >= h_sc.t_jump_s)
        sp->theta[0] += 0.3;
    sp->seq = plc_cycle_count(ctx);
    sp->t_ns = plc_cycle_start_ns(ctx);
    sp->ff_source = MODEL_FF_DM;
    if (model != sp->model) {
        sp->model = model;
        sp->model_epoch++;
    }
    /* Initial at the first cycle and after a parameter change, at the current rest pose */
    if (sp->seq == 1 || sp->param_generation != h_param->generation) {
        h_rq->count++;
        memcpy(h_rq->theta, sp->theta, sizeof h_rq->theta);
    }
    sp->param_generation = h_param->generation;
    sp->rates_valid = 0;
}

static const ModelOutput *h_find(PlcContext *ctx, const char *name)
{
    const void *v = NULL;
    int h = plc_pv_find(ctx, name);
    if (h >= 0)
        plc_pv_view(ctx, h, &model_type_output, &v);
    return v;
}

static void sink_cyclic(PlcContext *ctx, void *u)
{
    static const ModelOutput *dm1, *dm2;
    static const ModelInitialOutput *init;
    static ModelOutput none;
    (void)u;
    uint64_t k = plc_cycle_count(ctx);
    if (k == 1) {
        const void *v;
        dm1 = h_find(ctx, MODEL_PV_DM1);
        dm2 = h_find(ctx, MODEL_PV_DM2);
        plc_pv_view(ctx, plc_pv_find(ctx, MODEL_PV_INITIAL_OUTPUT), &model_type_initial_output,
                    &v);
        init = v;
    }
    if (k > H_MAXC)
        return;
    HRecord *r = &h_rec[k];
    r->sp = *h_sp;
    r->dm1 = dm1 ? *dm1 : none;
    r->dm2 = dm2 ? *dm2 : none;
    r->init = *init;
    h_cycles = k;
    h_nfail = plc_failures_latest(ctx, h_fail, 8);
    /* the exact model of class #1, from the previous cycle's completed set values */
    if (k > 1) {
        const ModelSetpoint *prev = &h_rec[k - 1].sp;
        double tau[4];
        if (dyn_inverse_dynamics(&h_param->P, prev->theta, prev->dtheta, prev->ddtheta, 0, tau) ==
            DYN_OK)
            delay_align_push_torque(&h_al[2], prev->seq, tau);
    }
    if (r->dm1.valid)
        delay_align_push_torque(&h_al[0], r->dm1.seq, r->dm1.tau);
    if (r->dm2.valid)
        delay_align_push_torque(&h_al[1], r->dm2.seq, r->dm2.tau);
    for (int i = 0; i < 3; i++) {
        assert_int_equal(delay_align_push_set(&h_al[i], k, h_sp->theta), 0);
        assert_int_equal(delay_align_output(&h_al[i], &r->out[i]), 0);
    }
}

/* Runs the scenario for n class-#1 cycles of the thesis layout (Figure 8.1's classes). */
static void h_run(const HScenario *sc, uint64_t n)
{
    PlcConfig cfg;
    char err[256];
    h_sc = *sc;
    memset(h_rec, 0, sizeof h_rec);
    h_cycles = 0;
    robot_param_default(&h_P);
    h_P2 = h_P;
    h_P2.MassLoad += 0.25;           /* the 0.25 kg payload of issue 9 */
    assert_int_equal(dynmodel_move_init(&h_mv, sc->move, &h_P, 0.0), 0);
    delay_align_init(&h_al[0], delay_align_delay(3200000, H_T1_NS));
    delay_align_init(&h_al[1], delay_align_delay(62400000, H_T1_NS));
    delay_align_init(&h_al[2], delay_align_delay(0, H_T1_NS));
    plc_registry_clear();
    PlcProgram m1 = {"Main1", main1_init, main1_cyclic, NULL, NULL};
    PlcProgram sk = {"Sink", NULL, sink_cyclic, NULL, NULL};
    assert_int_equal(plc_register_program(&m1), PLC_OK);
    assert_int_equal(plc_register_program(&sk), PLC_OK);
    assert_int_equal(model_programs_register(), PLC_OK);
    PlcRuntime *rt = plc_test_start(&cfg,
        "[system]\ncost_model = fixed\ncost = 10 us\n"
        "[class 1]\ncycle = 0.4 ms\ntolerance = 0.4 ms\nprograms = Main1, Jacobian1, Initial, Sink\n"
        "[class 3]\ncycle = 3.2 ms\ntolerance = 3.2 ms\nprograms = NeWmoving\n"
        "[class 5]\ncycle = 62.4 ms\ntolerance = 62.4 ms\nprograms = NewDynamic\n", 1, 0);
    PlcRunLimits lim = {n, 0, NULL};
    assert_int_equal(plc_emulate_run(rt, &lim, NULL), 0);
    (void)err;
    plc_runtime_exit(rt);
    plc_runtime_destroy(rt);
    plc_registry_clear();
}

#endif
