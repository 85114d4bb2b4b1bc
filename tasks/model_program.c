/* model_program.c -- init and cyclic part shared by the dynamic-model programs NeWmoving
 * (class #3) and NewDynamic (class #5): variables found and cached once, one runner cycle
 * on the class's consistent copy, every failure raised once with its status. */
#include "tasks/model_program.h"

#include <string.h>

static int find_view(PlcContext *ctx, const char *name, const PlcType *t, const void **p)
{
    int h = plc_pv_find(ctx, name);
    if (h < 0) {
        plc_log(ctx, PLC_LOG_ERROR, "%s: %s not declared (Main1 / Initial must run in class #1)",
                name, name);
        return h;
    }
    int rc = plc_pv_view(ctx, h, t, p);
    if (rc != 0)
        plc_log(ctx, PLC_LOG_ERROR, "%s: not of type %s", name, t->name);
    return rc != 0 ? rc : h;
}

int model_program_init(PlcContext *ctx, ModelProgram *m)
{
    const void *v;
    void *w;
    double h = (double)plc_cycle_time_ns(ctx) * 1e-9;
    if (!(h > 0.0))
        return PLC_ERR_STATE;
    model_runner_init(&m->runner, m->which, h);
    m->other = NULL;
    m->pv_other = -1;
    if ((m->pv_param = find_view(ctx, MODEL_PV_PARAM, &model_type_param_set, &v)) < 0)
        return m->pv_param;
    m->param = v;
    if ((m->pv_setpoint = find_view(ctx, MODEL_PV_SETPOINT, &model_type_setpoint, &v)) < 0)
        return m->pv_setpoint;
    m->setpoint = v;
    if ((m->pv_initial = find_view(ctx, MODEL_PV_INITIAL_OUTPUT, &model_type_initial_output,
                                   &v)) < 0)
        return m->pv_initial;
    m->initial = v;
    m->pv_out = plc_pv_declare_typed(ctx, m->out_name, &model_type_output, NULL, 0, NULL);
    if (m->pv_out < 0)
        return m->pv_out;
    if (plc_pv_edit(ctx, m->pv_out, &model_type_output, &w) != 0)
        return PLC_ERR_STATE;
    m->out = w;
    return PLC_OK;
}

void model_program_cyclic(PlcContext *ctx, ModelProgram *m)
{
    if (!m->other) {  /* the other model's class may initialise after ours */
        const void *v;
        int h = plc_pv_find(ctx, m->other_name);
        if (h >= 0 && plc_pv_view(ctx, h, &model_type_output, &v) == 0)
            m->other = v;
    }
    ModelEvent ev = model_runner_cycle(&m->runner, m->setpoint, m->param, m->initial, m->other,
                                       m->out);
    switch (ev) {
    case MODEL_EV_FAILED:
        plc_fail(ctx, m->out->status == DYNMODEL_NOT_CONVERGED ? PLC_FAIL_WARNING : PLC_FAIL_ERROR,
                 m->out->status, "%s: %s at seq %llu (|Phi| %.3g m^2): torques zeroed",
                 m->out_name, dynmodel_status_str((DynModelStatus)m->out->status),
                 (unsigned long long)m->out->seq, m->out->residual);
        break;
    case MODEL_EV_NO_START:
        plc_fail(ctx, PLC_FAIL_WARNING, DYNMODEL_NOT_INITIALISED,
                 "%s: selected at seq %llu with no hand-over and no Initial for parameter set %u",
                 m->out_name, (unsigned long long)m->setpoint->seq, m->param->generation);
        break;
    case MODEL_EV_STARTED:
        plc_log(ctx, PLC_LOG_INFO, "%s: started at seq %llu from %s", m->out_name,
                (unsigned long long)m->setpoint->seq,
                m->out->started_from == MODEL_START_HANDOVER ? "the other model" : "Initial");
        break;
    default:
        break;
    }
}
