/* dynmodel_study.h -- runs DynModel1/2 (or the IDA reference) along a reference move and
 * measures it against the exact model (robot/dynamics.h) at every cycle: max and RMS
 * torque error, peak torque, constraint residual. Header-only, shared by the tests in
 * tests/dynmodel/ and the figures program tests/bench/dynmodel_figures.c. */
#ifndef DYNMODEL_STUDY_H
#define DYNMODEL_STUDY_H

#include <math.h>
#include <string.h>
#include "robot/dynamics.h"
#include "robot/dynmodel.h"
#include "tests/support/dynmodel_moves.h"
#include "tests/support/ida_reference.h"

typedef struct DynStudy {
    double err_max;   /* N m, max over cycles and axes of |tau - tau_exact| */
    double err_rms;   /* N m, RMS over cycles and axes */
    double peak;      /* N m, max |tau_exact| along the move */
    double res_max;   /* m², max |Phi| of the published states */
    double res_end;   /* m², |Phi| of the last cycle */
    long cycles;      /* cycles run */
    long not_converged; /* DynModel2 cycles that returned NOT_CONVERGED */
    int status;       /* first status other than OK / NOT_CONVERGED, else OK */
    double t_fail;    /* s, time of that status */
} DynStudy;

/* Clears *s and puts *st in the consistent state of the move at t = 0 (Initial). */
static inline int study_start(const RobotParameter *P, const DynMove *mv, DynStudy *s,
                              DynModelState *st)
{
    double th[4], dth[4], ddth[4];
    memset(s, 0, sizeof(*s));
    if (dynmodel_move_joint((void *)mv, 0.0, th, dth, ddth) ||
        dynmodel_initial(P, st, th, dth, ddth, NULL) != DYNMODEL_OK)
        return -1;
    return 0;
}

/* One published output at time t against the exact model: errors, peak, residual. sq
 * sums the squared errors. Returns -1 when the move or the exact model fails there. */
static inline int study_record(const RobotParameter *P, const DynMove *mv, double t,
                               const DynModelOutput *o, DynStudy *s, double *sq)
{
    double th[4], dth[4], ddth[4], ref[4];
    int i;
    if (dynmodel_move_joint((void *)mv, t, th, dth, ddth) ||
        dyn_inverse_dynamics(P, th, dth, ddth, 0, ref) != DYN_OK)
        return -1;
    for (i = 0; i < 4; i++) {
        double e = fabs(o->tau[i] - ref[i]);
        s->err_max = fmax(s->err_max, e);
        s->peak = fmax(s->peak, fabs(ref[i]));
        *sq += e * e;
    }
    s->res_max = fmax(s->res_max, o->residual);
    s->res_end = o->residual;
    s->cycles++;
    return 0;
}

static inline void study_finish(DynStudy *s, double sq)
{
    s->err_rms = s->cycles ? sqrt(sq / (4.0 * s->cycles)) : 0.0;
}

/* model 1 or 2 along mv at cfg->h, from Initial at t = 0, over [0, mv->t_end]. Returns 0,
 * or -1 when the move or the exact model fails (not the model under study). */
static inline int study_model(const RobotParameter *P, const DynMove *mv, int model,
                              const DynModelConfig *cfg, DynStudy *s)
{
    double th[4], dth[4], ddth[4], sq = 0.0;
    long k, n = (long)ceil(mv->t_end / cfg->h - 1e-9);
    DynModelState st;
    DynModelOutput o;

    if (study_start(P, mv, s, &st))
        return -1;
    for (k = 0; k <= n; k++) {
        double t = k * cfg->h;
        DynModelStatus r;
        if (dynmodel_move_joint((void *)mv, t, th, dth, ddth))
            return -1;
        r = model == 1 ? dynmodel1_cycle(P, cfg, &st, th, dth, ddth, &o)
                       : dynmodel2_cycle(P, cfg, &st, th, dth, ddth, &o);
        if (r == DYNMODEL_NOT_CONVERGED)
            s->not_converged++;
        else if (r != DYNMODEL_OK) {
            s->status = r;
            s->t_fail = t;
            break;
        }
        if (study_record(P, mv, t, &o, s, &sq))
            return -1;
    }
    study_finish(s, sq);
    return 0;
}

/* The IDA reference along mv, sampled every dt. Returns 0, -1 on a set-up failure, or the
 * IDA flag / status of a failed advance. */
static inline int study_ida(const RobotParameter *P, DynMove *mv, double dt,
                            const IdaReferenceConfig *cfg, DynStudy *s)
{
    long k, n = (long)ceil(mv->t_end / dt - 1e-9);
    DynModelState st;
    DynModelOutput o;
    IdaReference *r;
    double sq = 0.0;
    int rc = 0;

    if (study_start(P, mv, s, &st))
        return -1;
    r = ida_reference_create(P, dynmodel_move_joint, mv, 0.0, st.p, st.dp, cfg);
    if (!r)
        return -1;
    for (k = 1; k <= n; k++) {
        double t = k * dt;
        if ((rc = ida_reference_advance(r, t, &o, NULL, NULL)) != 0)
            break;
        if (study_record(P, mv, t, &o, s, &sq)) {
            rc = -1;
            break;
        }
    }
    study_finish(s, sq);
    ida_reference_destroy(r);
    return rc;
}

#endif
