/* Initial.c -- thesis 8.2's Initial (class #1, on demand): a consistent model state at any
 * rest pose (dynmodel_initial: p by closed-form FK polished by Newton on Φ, λ and the torques
 * from the static equilibrium), answered in the cycle of the request, for the models' start at
 * home, after a model switch without a hand-over, and after a parameter change. */
#include "tasks/model_programs.h"

#include <string.h>

#include "robot/dynmodel.h"
#include "tasks/model_interface.h"

typedef struct Initial {
    const ModelParamSet *param;
    const ModelInitialRequest *request;
    ModelInitialOutput *out;
} Initial;

static Initial initial;

static int initial_init(PlcContext *ctx, void *user)
{
    Initial *in = user;
    const void *v;
    void *w;
    int hp = plc_pv_find(ctx, MODEL_PV_PARAM), hr = plc_pv_find(ctx, MODEL_PV_INITIAL_REQUEST);
    if (hp < 0 || hr < 0) {
        plc_log(ctx, PLC_LOG_ERROR, "Initial: %s / %s not declared (Main1 runs before it)",
                MODEL_PV_PARAM, MODEL_PV_INITIAL_REQUEST);
        return PLC_ERR_NOT_FOUND;
    }
    if (plc_pv_view(ctx, hp, &model_type_param_set, &v) != 0)
        return PLC_ERR_TYPE;
    in->param = v;
    if (plc_pv_view(ctx, hr, &model_type_initial_request, &v) != 0)
        return PLC_ERR_TYPE;
    in->request = v;
    int ho = plc_pv_declare_typed(ctx, MODEL_PV_INITIAL_OUTPUT, &model_type_initial_output, NULL,
                                  0, NULL);
    if (ho < 0 || plc_pv_edit(ctx, ho, &model_type_initial_output, &w) != 0)
        return ho < 0 ? ho : PLC_ERR_STATE;
    in->out = w;
    return PLC_OK;
}

static void initial_cyclic(PlcContext *ctx, void *user)
{
    Initial *in = user;
    const ModelInitialRequest *rq = in->request;
    ModelInitialOutput *o = in->out;
    static const double zero[MODEL_AXES];
    DynModelState st;
    DynModelOutput dm;
    if (rq->count == o->count)
        return;
    DynModelStatus s = dynmodel_initial(&in->param->P, &st, rq->theta, zero, zero, &dm);
    memset(o, 0, sizeof(*o));
    o->count = rq->count;
    o->param_generation = in->param->generation;
    o->status = s;
    memcpy(o->theta, rq->theta, sizeof(o->theta));
    if (s == DYNMODEL_OK && in->param->generation != 0) {
        memcpy(o->p, st.p, sizeof(o->p));
        memcpy(o->dp, st.dp, sizeof(o->dp));
        memcpy(o->lambda, st.lambda, sizeof(o->lambda));
        memcpy(o->tau, dm.tau, sizeof(o->tau));
    } else {
        if (s == DYNMODEL_OK)
            o->status = DYNMODEL_BAD_PARAM;   /* no parameter set applied yet */
        plc_fail(ctx, PLC_FAIL_ERROR, o->status, "Initial: %s at the pose of request %u",
                 dynmodel_status_str((DynModelStatus)o->status), rq->count);
    }
}

const PlcProgram initial_program = {"Initial", initial_init, initial_cyclic, NULL, &initial};
