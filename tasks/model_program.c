/* model_program.c -- init and cyclic part shared by the dynamic-model programs NeWmoving
 * (class #3) and NewDynamic (class #5): variables found and cached once, one runner cycle
 * on the class's consistent copy, every failure raised once with its status. */
#include "tasks/model_program.h"

#include <string.h>

/* A class-#1 input: its handle and view, PLC_ERR_NOT_FOUND when not declared (Main1 absent,
 * e.g. stubbed by --stub-missing: the program then idles), another error for a wrong type. */
static int find_view(PlcContext *ctx, const char *name, const PlcType *t, const void **p)
{
    int h = plc_pv_find(ctx, name);
    if (h < 0)
        return PLC_ERR_NOT_FOUND;
    int rc = plc_pv_view(ctx, h, t, p);
    if (rc != 0)
        plc_log(ctx, PLC_LOG_ERROR, "%s: not of type %s", name, t->name);
    return rc != 0 ? rc : h;
}

int model_program_init(PlcContext *ctx, ModelProgram *m)
{
    const void *vp = NULL, *vs = NULL, *vi = NULL;
    void *w;
    double h = (double)plc_cycle_time_ns(ctx) * 1e-9;
    if (!(h > 0.0))
        return PLC_ERR_STATE;
    model_runner_init(&m->runner, m->which, h);
    m->other = NULL;
    m->pv_other = -1;
    m->pv_out = plc_pv_declare_typed(ctx, m->out_name, &model_type_output, NULL, 0, NULL);
    if (m->pv_out < 0)
        return m->pv_out;
    if (plc_pv_edit(ctx, m->pv_out, &model_type_output, &w) != 0)
        return PLC_ERR_STATE;
    m->out = w;
    m->pv_param = find_view(ctx, MODEL_PV_PARAM, &model_type_param_set, &vp);
    m->pv_setpoint = find_view(ctx, MODEL_PV_SETPOINT, &model_type_setpoint, &vs);
    m->pv_initial = find_view(ctx, MODEL_PV_INITIAL_OUTPUT, &model_type_initial_output, &vi);
    if (m->pv_param == PLC_ERR_NOT_FOUND || m->pv_setpoint == PLC_ERR_NOT_FOUND ||
        m->pv_initial == PLC_ERR_NOT_FOUND) {
        plc_log(ctx, PLC_LOG_WARN, "%s: %s, %s or %s not declared (no Main1 / Initial in class "
                "#1): the model idles", m->out_name, MODEL_PV_PARAM, MODEL_PV_SETPOINT,
                MODEL_PV_INITIAL_OUTPUT);
        m->param = NULL, m->setpoint = NULL, m->initial = NULL;
        return PLC_OK;
    }
    if (m->pv_param < 0 || m->pv_setpoint < 0 || m->pv_initial < 0)
        return PLC_ERR_TYPE;
    m->param = vp, m->setpoint = vs, m->initial = vi;
    return PLC_OK;
}

void model_program_cyclic(PlcContext *ctx, ModelProgram *m)
{
    if (!m->setpoint)
        return;   /* idle: no Main1 in this table */
    if (m->pv_other == -1) {  /* the other model's class initialised after ours: look once */
        const void *v;
        int h = plc_pv_find(ctx, m->other_name);
        m->pv_other = h >= 0 ? h : PLC_ERR_NOT_FOUND;   /* not in the table: no hand-over */
        if (h >= 0 && plc_pv_view(ctx, h, &model_type_output, &v) == 0)
            m->other = v;
    }
    ModelEvent ev = model_runner_cycle(&m->runner, m->setpoint, m->param, m->initial, m->other,
                                       m->out);
    m->out->cycle_ns = plc_cycle_time_ns(ctx);   /* where the table put us: Main1's delay */
    switch (ev) {
    case MODEL_EV_FAILED:
        /* NOT_CONVERGED still publishes torques; DIVERGED is issue 9 item 4's fallback to
         * the exact model (Main1), listed by ErrorHandling, not a stop: both warnings */
        plc_fail(ctx, m->out->status == DYNMODEL_NOT_CONVERGED ||
                              m->out->status == DYNMODEL_DIVERGED ? PLC_FAIL_WARNING
                                                                  : PLC_FAIL_ERROR,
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
                m->out->started_from == MODEL_START_HANDOVER ? "the other model"
                : m->out->started_from == MODEL_START_OWN    ? "its own Initial at this pose"
                                                             : "Initial");
        break;
    default:
        break;
    }
}
