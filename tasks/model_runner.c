/* model_runner.c -- one cycle of a dynamic-model program: select / idle, (re)start from the
 * other model's state (thesis 8.2) or from Initial, the DynModel1/2 step on one seq of set
 * values, the published output. Bounded: one step, at most CONITER projections. */
#include "tasks/model_runner.h"

#include <string.h>

void model_runner_init(ModelRunner *r, int which, double h)
{
    memset(r, 0, sizeof(*r));
    r->which = which;
    dynmodel_config_default(&r->cfg, h);
}

/* An output another model may start from: same parameter set, the run just before ours
 * (epoch - 1: Main1 switched from that model to this one), a state that did not fail. */
static int handover_usable(const ModelOutput *o, const ModelSetpoint *sp, const ModelParamSet *ps)
{
    return o && o->steps > 0 && !o->diverged && o->param_generation == ps->generation &&
           o->model_epoch + 1u == sp->model_epoch &&
           (o->status == DYNMODEL_OK || o->status == DYNMODEL_NOT_CONVERGED);
}

/* Initial.output of this parameter set at exactly this seq's set values (a rest pose:
 * Initial computes with zero rates). */
static int initial_matches(const ModelInitialOutput *init, const ModelSetpoint *sp,
                           const ModelParamSet *ps)
{
    if (!init || init->status != DYNMODEL_OK || init->count == 0 ||
        init->param_generation != ps->generation)
        return 0;
    for (int i = 0; i < MODEL_AXES; i++)   /* ==, not memcmp: a rate may be -0.0 */
        if (init->theta[i] != sp->theta[i] || sp->dtheta[i] != 0.0 || sp->ddtheta[i] != 0.0)
            return 0;
    return 1;
}

/* Start a run: the other model's p, ṗ, λ (8.2), else Initial.output when it was computed at
 * this seq's pose, else Initial's own computation at this seq's set values (dynmodel_initial,
 * bounded: closed-form FK and DYNMODEL_INIT_ITER Newton steps). Main1 requests an Initial at
 * home and after a parameter change, not at every selection: a model selected at rest after
 * a feed-forward change, or after its own run ended, found Initial.output of an earlier pose
 * (up to the workspace's size away) and its first projection could not bring that state
 * back (soak seed 101, 173.536 s: NewDynamic DIVERGED at rest, |Φ| 0.06 m²). The hand-over
 * state belongs to an earlier seq (the other model's last sample), so the first step of
 * either model projects it onto this seq's set values. */
static int runner_start(ModelRunner *r, const ModelSetpoint *sp, const ModelParamSet *ps,
                        const ModelInitialOutput *init, const ModelOutput *other)
{
    DynModelState own;
    const double *p, *dp, *lambda;
    if (handover_usable(other, sp, ps)) {
        p = other->p, dp = other->dp, lambda = other->lambda;
        r->started_from = MODEL_START_HANDOVER;
    } else if (initial_matches(init, sp, ps)) {
        p = init->p, dp = init->dp, lambda = init->lambda;
        r->started_from = MODEL_START_INITIAL;
    } else if (sp->rates_valid &&
               dynmodel_initial(&ps->P, &own, sp->theta, sp->dtheta, sp->ddtheta, NULL) ==
                   DYNMODEL_OK) {
        p = own.p, dp = own.dp, lambda = own.lambda;
        r->started_from = MODEL_START_OWN;
    } else {
        return -1;
    }
    memset(&r->st, 0, sizeof(r->st));
    memcpy(r->st.p, p, sizeof(r->st.p));
    memcpy(r->st.dp, dp, sizeof(r->st.dp));
    memcpy(r->st.lambda, lambda, sizeof(r->st.lambda));
    r->st.initialised = 1;
    r->running = 1;
    r->epoch = sp->model_epoch;
    r->param_generation = ps->generation;
    r->project_first = 1;
    r->reprojections = 0;
    r->reported = DYNMODEL_OK;
    return 0;
}

static void publish_idle(const ModelRunner *r, const ModelSetpoint *sp, ModelOutput *out,
                         int status)
{
    /* keep the last state (p, ṗ, λ, epoch, steps) for the other model's start */
    memset(out->tau, 0, sizeof(out->tau));
    out->active = 0;
    out->valid = 0;
    if (status >= 0)
        out->status = status;
    (void)r;
    (void)sp;
}

ModelEvent model_runner_cycle(ModelRunner *r, const ModelSetpoint *sp, const ModelParamSet *ps,
                              const ModelInitialOutput *init, const ModelOutput *other,
                              ModelOutput *out)
{
    ModelEvent ev = MODEL_EV_NONE;
    DynModelOutput o;
    DynModelStatus s;

    if (!sp || !ps || sp->seq == 0 || sp->model != r->which) {
        r->running = 0;
        publish_idle(r, sp, out, -1);
        return MODEL_EV_NONE;
    }
    if (sp->seq == r->last_seq && r->running)
        return MODEL_EV_NONE;   /* no new set values (class #1 stalled): publish nothing new */
    if (ps->generation == 0 || sp->param_generation != ps->generation) {
        r->running = 0;
        publish_idle(r, sp, out, DYNMODEL_BAD_PARAM);
        return MODEL_EV_NONE;   /* set values of another parameter set: wait for Main1 */
    }
    if (!r->running || r->epoch != sp->model_epoch || r->param_generation != ps->generation) {
        if (runner_start(r, sp, ps, init, other) != 0) {
            r->running = 0;
            publish_idle(r, sp, out, DYNMODEL_NOT_INITIALISED);
            out->seq = sp->seq;
            out->t_ns = sp->t_ns;
            return MODEL_EV_NO_START;
        }
        out->steps = 0;
        out->diverged = 0;
        out->started_from = r->started_from;
        ev = MODEL_EV_STARTED;
    }
    if (!sp->rates_valid) {
        s = DYNMODEL_BAD_INPUT;   /* θ̇, θ̈ of this seq missing (Jacobian1 failed) */
        memset(&o, 0, sizeof(o));
    } else if (r->which == MODEL_SEL_DM2 || r->project_first) {
        s = dynmodel2_cycle(&ps->P, &r->cfg, &r->st, sp->theta, sp->dtheta, sp->ddtheta, &o);
        if (s == DYNMODEL_OK || s == DYNMODEL_NOT_CONVERGED)
            r->project_first = 0;
    } else {
        s = dynmodel1_cycle(&ps->P, &r->cfg, &r->st, sp->theta, sp->dtheta, sp->ddtheta, &o);
        if (s == DYNMODEL_OK && o.residual > MODEL_DM1_REPROJECT_M2) {
            r->project_first = 1;   /* the drift: the next step projects (model_runner.h) */
            r->reprojections++;
        }
    }
    r->last_seq = sp->seq;

    out->seq = sp->seq;
    out->t_ns = sp->t_ns;
    out->status = s;
    out->iterations = o.iterations;
    out->residual = o.residual;
    out->model_epoch = r->epoch;
    out->param_generation = r->param_generation;
    out->active = 1;
    out->diverged = (uint8_t)(r->st.diverged != 0);
    if (s == DYNMODEL_OK || s == DYNMODEL_NOT_CONVERGED) {
        memcpy(out->tau, o.tau, sizeof(out->tau));
        memcpy(out->p, r->st.p, sizeof(out->p));
        memcpy(out->dp, r->st.dp, sizeof(out->dp));
        memcpy(out->lambda, r->st.lambda, sizeof(out->lambda));
        out->valid = 1;
        out->steps++;
        if (s == DYNMODEL_NOT_CONVERGED && r->reported != s)
            ev = MODEL_EV_FAILED;   /* a warning, once: the torques are still published */
        r->reported = s;
    } else {
        memset(out->tau, 0, sizeof(out->tau));
        out->valid = 0;
        if (s != r->reported)
            ev = MODEL_EV_FAILED;   /* an edge: the failure channel gets it once */
        r->reported = s;
    }
    return ev;
}
