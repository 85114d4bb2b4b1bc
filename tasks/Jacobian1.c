/* Jacobian1.c -- thesis 8.2's Jacobian1 (class #1, after Main1): the joint velocity and
 * acceleration of axes 1-3 from the plate's ṗ, p̈ (robot/kinematics.h: inverse Jacobian and
 * its derivative), completing Main1.setpoint in place in the same cycle, so the seq that is
 * handed over at class #1's cycle end carries θ, θ̇, θ̈ of one instant. */
#include "tasks/model_programs.h"

#include <string.h>

#include "robot/kinematics.h"
#include "tasks/model_interface.h"

int jacobian1_rates(const RobotParameter *P, const double p[3], const double dp[3],
                    const double ddp[3], double dtheta[MODEL_AXES], double ddtheta[MODEL_AXES])
{
    double th[3], dth[3], ddth[3];
    KinInfo info;
    KinStatus s = kin_joint_acceleration(P, p, dp, ddp, th, dth, ddth, &info);
    if (s != KIN_OK) {
        memset(dth, 0, sizeof dth);
        memset(ddth, 0, sizeof ddth);
    }
    memcpy(dtheta, dth, sizeof dth);   /* axes 1-3; the 4th axis is commanded in joint space */
    memcpy(ddtheta, ddth, sizeof ddth);
    return (int)s;
}

typedef struct Jacobian1 {
    const ModelParamSet *param;
    ModelSetpoint *setpoint;       /* Main1's, edited in place (same class) */
    ModelJacobianOutput *out;
    int reported;                  /* last status raised (edges only) */
} Jacobian1;

static Jacobian1 jac;

static int jac_init(PlcContext *ctx, void *user)
{
    Jacobian1 *j = user;
    const void *v;
    void *w;
    int hp = plc_pv_find(ctx, MODEL_PV_PARAM), hs = plc_pv_find(ctx, MODEL_PV_SETPOINT);
    if (hp < 0 || hs < 0) {
        plc_log(ctx, PLC_LOG_ERROR, "Jacobian1: %s / %s not declared (Main1 runs before it)",
                MODEL_PV_PARAM, MODEL_PV_SETPOINT);
        return PLC_ERR_NOT_FOUND;
    }
    if (plc_pv_view(ctx, hp, &model_type_param_set, &v) != 0 ||
        plc_pv_edit(ctx, hs, &model_type_setpoint, &w) != 0)
        return PLC_ERR_TYPE;   /* type mismatch, or Main1.setpoint not produced by class #1 */
    j->param = v;
    j->setpoint = w;
    int ho = plc_pv_declare_typed(ctx, MODEL_PV_JACOBIAN, &model_type_jacobian_output, NULL, 0,
                                  NULL);
    if (ho < 0 || plc_pv_edit(ctx, ho, &model_type_jacobian_output, &w) != 0)
        return ho < 0 ? ho : PLC_ERR_STATE;
    j->out = w;
    j->reported = 0;
    return PLC_OK;
}

static void jac_cyclic(PlcContext *ctx, void *user)
{
    Jacobian1 *j = user;
    ModelSetpoint *sp = j->setpoint;
    if (sp->seq == 0 || sp->rates_valid || j->out->seq == sp->seq)
        return;   /* nothing published, or Main1 filled the rates itself */
    int s = jacobian1_rates(&j->param->P, sp->p, sp->dp, sp->ddp, sp->dtheta, sp->ddtheta);
    j->out->seq = sp->seq;
    j->out->status = s;
    sp->rates_valid = (uint8_t)(s == KIN_OK);
    if (s != KIN_OK && s != j->reported)
        plc_fail(ctx, PLC_FAIL_ERROR, s, "Jacobian1: %s at seq %llu: no joint rates",
                 kin_status_str((KinStatus)s), (unsigned long long)sp->seq);
    j->reported = s;
}

const PlcProgram jacobian1_program = {"Jacobian1", jac_init, jac_cyclic, NULL, &jac};
