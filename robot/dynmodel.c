/* dynmodel.c -- per-cycle drivers of DynModel1 / DynModel2 and Initial around the
 * generated kernels (generated/delta_dynmodel1.c, delta_dynmodel2.c, delta_jacobian.c,
 * delta_initial.c). The kernels are straight-line code returning a DeltaStatus; this file
 * holds what they leave out: input and state checks, the bounded Newton loop (CONITER,
 * CONTOL), the divergence bound, the status and the motor side (dyn_motor_torques). */
#include <math.h>
#include <string.h>
#include "robot/dynamics.h"
#include "robot/dynmodel.h"
#include "generated/delta_dynmodel1.h"
#include "generated/delta_dynmodel2.h"
#include "generated/delta_initial.h"
#include "generated/delta_jacobian.h"
#include "robot/finite.h"
#include "robot/kinematics.h"

/* A singular Φ_p is the kernels' DELTA_SINGULAR: the one measure σ = det Φ_p / Π|rows|
 * of generated/delta_status.h, the same the exact model (robot/dynamics.c) refuses. */

/* Initial polishes the closed-form pose until |Φ| is at rounding level (|Φ| ~ l3²·1e-16):
 * from a start within ~1e-12 m² Newton needs one or two of these. */
#define DYNMODEL_INIT_ITER 8
#define DYNMODEL_INIT_TOL 1e-15

const char *dynmodel_status_str(DynModelStatus s)
{
    switch (s) {
    case DYNMODEL_OK: return "ok";
    case DYNMODEL_BAD_INPUT: return "non-finite input";
    case DYNMODEL_BAD_CONFIG: return "bad configuration";
    case DYNMODEL_BAD_PARAM: return "parameter set outside the model's valid range";
    case DYNMODEL_NOT_INITIALISED: return "not initialised";
    case DYNMODEL_SINGULAR: return "singular constraint Jacobian";
    case DYNMODEL_OUT_OF_RANGE: return "outside the model's valid range";
    case DYNMODEL_DIVERGED: return "diverged";
    case DYNMODEL_NOT_CONVERGED: return "projection not converged";
    }
    return "unknown status";
}

void dynmodel_config_default(DynModelConfig *cfg, double h)
{
    cfg->h = h;
    cfg->alpha = 0.0;
    cfg->beta = 0.0;
    cfg->coniter = DYNMODEL_DEFAULT_CONITER;
    cfg->contol = DYNMODEL_DEFAULT_CONTOL;
    cfg->residual_max = DYNMODEL_DEFAULT_RESIDUAL_MAX;
}

static void output_invalid(DynModelOutput *out, double residual, int iterations)
{
    memset(out, 0, sizeof(*out));
    out->residual = residual;
    out->iterations = iterations;
    out->valid = 0;
}

/* A singular, out-of-range or non-finite outcome with a NaN or infinite parameter in the
 * set is the parameters' fault, not the motion's: BAD_PARAM (not sticky, unlike DIVERGED).
 * Checked only on failure, so the normal cycle does not pay for the walk over the set. */
static DynModelStatus blame_params(const RobotParameter *P, DynModelStatus st)
{
    if ((st == DYNMODEL_SINGULAR || st == DYNMODEL_OUT_OF_RANGE || st == DYNMODEL_DIVERGED) &&
        !dyn_params_finite(P))
        return DYNMODEL_BAD_PARAM;
    return st;
}

/* The generated step at (θ, θ̇, θ̈, p, ṗ): outputs into *out, next state into x_next. */
static DynModelStatus step_generated(const RobotParameter *P, const double cfg[3],
                                  const double theta[4], const double dtheta[4],
                                  const double ddtheta[4], const double p[3],
                                  const double dp[3], double x_next[6], DynModelOutput *out)
{
    double tau_arm[4], phi_norm;

    memset(out, 0, sizeof(*out));
    if (!dyn_params_in_range(P))
        return DYNMODEL_BAD_PARAM;
    if (!dyn_shaft_in_range(P, p))
        return DYNMODEL_OUT_OF_RANGE;
    if (delta_dynmodel1_step(P, theta, dtheta, ddtheta, p, dp, cfg, x_next, out->ddp,
                             out->lambda, tau_arm, &phi_norm) != DELTA_OK)
        return DYNMODEL_SINGULAR;
    dyn_motor_torques(P, tau_arm, out->tau);
    out->residual = phi_norm;
    if (!robot_all_finite(x_next, 6) || !robot_all_finite(out->ddp, 3) || !robot_all_finite(out->lambda, 3) ||
        !robot_all_finite(out->tau, 4) || !isfinite(phi_norm))
        return DYNMODEL_DIVERGED;
    out->valid = 1;
    return DYNMODEL_OK;
}

static DynModelStatus step_kernel(const RobotParameter *P, const double cfg[3],
                                  const double theta[4], const double dtheta[4],
                                  const double ddtheta[4], const double p[3],
                                  const double dp[3], double x_next[6], DynModelOutput *out)
{
    return blame_params(P, step_generated(P, cfg, theta, dtheta, ddtheta, p, dp, x_next, out));
}

DynModelStatus dynmodel_evaluate(const RobotParameter *P, double alpha, double beta,
                                 const double theta[4], const double dtheta[4],
                                 const double ddtheta[4], const double p[3],
                                 const double dp[3], DynModelOutput *out)
{
    double cfg[3] = {0.0, alpha, beta}, x_next[6];
    DynModelStatus st = step_kernel(P, cfg, theta, dtheta, ddtheta, p, dp, x_next, out);
    if (st != DYNMODEL_OK)
        output_invalid(out, out->residual, 0);
    return st;
}

static int config_ok(const DynModelConfig *c)
{
    return isfinite(c->h) && c->h > 0.0 && isfinite(c->alpha) && c->alpha >= 0.0 &&
           isfinite(c->beta) && c->beta >= 0.0 && c->coniter >= 0 && c->coniter <= 100 &&
           isfinite(c->contol) && c->contol > 0.0 && isfinite(c->residual_max) &&
           c->residual_max > 0.0;
}

static int inputs_ok(const double theta[4], const double dtheta[4], const double ddtheta[4])
{
    return robot_all_finite(theta, 4) && robot_all_finite(dtheta, 4) && robot_all_finite(ddtheta, 4);
}

/* The checks both models make before touching the state. */
static DynModelStatus entry_checks(const DynModelConfig *cfg, const DynModelState *s,
                                   const double theta[4], const double dtheta[4],
                                   const double ddtheta[4])
{
    if (!config_ok(cfg))
        return DYNMODEL_BAD_CONFIG;
    if (!s->initialised)
        return DYNMODEL_NOT_INITIALISED;
    if (s->diverged)
        return DYNMODEL_DIVERGED;
    if (!inputs_ok(theta, dtheta, ddtheta))
        return DYNMODEL_BAD_INPUT;
    return DYNMODEL_OK;
}

/* Evaluate at (p, ṗ), apply the divergence bound, then commit the Euler update. */
static DynModelStatus step_and_commit(const RobotParameter *P, const DynModelConfig *cfg,
                                      DynModelState *s, const double theta[4],
                                      const double dtheta[4], const double ddtheta[4],
                                      const double p[3], const double dp[3], int iterations,
                                      DynModelOutput *out)
{
    double k[3] = {cfg->h, cfg->alpha, cfg->beta}, x_next[6];
    DynModelOutput o;
    DynModelStatus st = step_kernel(P, k, theta, dtheta, ddtheta, p, dp, x_next, &o);

    if (st == DYNMODEL_OK && !(o.residual <= cfg->residual_max))
        st = DYNMODEL_DIVERGED;
    if (st != DYNMODEL_OK) {
        if (st == DYNMODEL_DIVERGED)
            s->diverged = 1;
        output_invalid(out, st == DYNMODEL_DIVERGED ? o.residual : 0.0, iterations);
        return st;
    }
    memcpy(s->p, x_next, sizeof(s->p));
    memcpy(s->dp, x_next + 3, sizeof(s->dp));
    memcpy(s->lambda, o.lambda, sizeof(s->lambda));
    s->steps++;
    o.iterations = iterations;
    *out = o;
    return DYNMODEL_OK;
}

DynModelStatus dynmodel1_cycle(const RobotParameter *P, const DynModelConfig *cfg,
                               DynModelState *s, const double theta[4],
                               const double dtheta[4], const double ddtheta[4],
                               DynModelOutput *out)
{
    DynModelStatus st = entry_checks(cfg, s, theta, dtheta, ddtheta);
    if (st != DYNMODEL_OK) {
        output_invalid(out, 0.0, 0);
        return st;
    }
    return step_and_commit(P, cfg, s, theta, dtheta, ddtheta, s->p, s->dp, 0, out);
}

/* Newton on Φ(θ, p) = 0: at most maxiter updates, stopping once |Φ| < tol. Returns 1 when
 * Φ_p is singular on the way; *residual is |Φ| before the last update made. */
static int project_position(const RobotParameter *P, const double theta[4], double p[3],
                            int maxiter, double tol, double *residual, int *iterations)
{
    double p_new[3], phi_norm;
    int it;

    *iterations = 0;
    *residual = 0.0;
    for (it = 0; it < maxiter; it++) {
        DeltaStatus st = delta_dynmodel2_project(P, theta, p, p_new, &phi_norm);
        *residual = phi_norm;
        if (!(phi_norm >= tol))
            return 0;
        if (st != DELTA_OK)
            return 1;
        memcpy(p, p_new, sizeof(p_new));
        *iterations = it + 1;
    }
    return 0;
}

/* ṗ onto Φ_p ṗ = −Φ_θ θ̇ at the projected p. Returns 1 when singular. */
static int project_velocity(const RobotParameter *P, const double theta[4],
                            const double dtheta[4], const double p[3], double dp[3])
{
    double J[9];
    return delta_jacobian_velocity(P, theta, dtheta, p, J, dp) != DELTA_OK;
}

DynModelStatus dynmodel2_cycle(const RobotParameter *P, const DynModelConfig *cfg,
                               DynModelState *s, const double theta[4],
                               const double dtheta[4], const double ddtheta[4],
                               DynModelOutput *out)
{
    double p[3], dp[3], residual;
    int iterations;
    DynModelStatus st = entry_checks(cfg, s, theta, dtheta, ddtheta);

    if (st == DYNMODEL_OK && !dyn_params_in_range(P))
        st = DYNMODEL_BAD_PARAM;
    if (st != DYNMODEL_OK) {
        output_invalid(out, 0.0, 0);
        return st;
    }
    memcpy(p, s->p, sizeof(p));
    if (project_position(P, theta, p, cfg->coniter, cfg->contol, &residual, &iterations) ||
        project_velocity(P, theta, dtheta, p, dp)) {
        output_invalid(out, residual, iterations);
        return blame_params(P, DYNMODEL_SINGULAR);
    }
    st = step_and_commit(P, cfg, s, theta, dtheta, ddtheta, p, dp, iterations, out);
    if (st == DYNMODEL_OK && !(out->residual < cfg->contol))
        return DYNMODEL_NOT_CONVERGED;
    return st;
}

/* Closed-form pose, then Newton on the generated Φ down to rounding level. */
static DynModelStatus initial_pose(const RobotParameter *P, const double theta[4],
                                   double p[3])
{
    double residual;
    int iterations;
    KinStatus ks = kin_forward(P, theta, p, NULL);

    if (ks == KIN_SINGULAR)
        return DYNMODEL_SINGULAR;
    if (ks != KIN_OK)
        return DYNMODEL_OUT_OF_RANGE;
    if (project_position(P, theta, p, DYNMODEL_INIT_ITER, DYNMODEL_INIT_TOL, &residual,
                         &iterations))
        return DYNMODEL_SINGULAR;
    return dyn_shaft_in_range(P, p) ? DYNMODEL_OK : DYNMODEL_OUT_OF_RANGE;
}

static int at_rest(const double dtheta[4], const double ddtheta[4])
{
    int i;
    for (i = 0; i < 4; i++)
        if (dtheta[i] != 0.0 || ddtheta[i] != 0.0)
            return 0;
    return 1;
}

DynModelStatus dynmodel_initial(const RobotParameter *P, DynModelState *s,
                                const double theta[4], const double dtheta[4],
                                const double ddtheta[4], DynModelOutput *out)
{
    double p[3], dp[3], tau_arm[4];
    DynModelOutput o;
    DynModelStatus st;

    if (!inputs_ok(theta, dtheta, ddtheta))
        return DYNMODEL_BAD_INPUT;
    if (!dyn_params_in_range(P))
        return DYNMODEL_BAD_PARAM;
    if ((st = initial_pose(P, theta, p)) != DYNMODEL_OK)
        return blame_params(P, st);
    if (project_velocity(P, theta, dtheta, p, dp))
        return blame_params(P, DYNMODEL_SINGULAR);
    if ((st = dynmodel_evaluate(P, 0.0, 0.0, theta, dtheta, ddtheta, p, dp, &o)) != DYNMODEL_OK)
        return st;
    if (at_rest(dtheta, ddtheta)) {
        /* The static equilibrium: the same numbers as the dynamics at rest, from the
         * gravity terms alone (thesis 4.2's Initial). */
        if (delta_initial_rest(P, theta, p, o.lambda, tau_arm) != DELTA_OK)
            return DYNMODEL_SINGULAR;
        dyn_motor_torques(P, tau_arm, o.tau);
    }
    memset(s, 0, sizeof(*s));
    memcpy(s->p, p, sizeof(p));
    memcpy(s->dp, dp, sizeof(dp));
    memcpy(s->lambda, o.lambda, sizeof(s->lambda));
    s->initialised = 1;
    if (out)
        *out = o;
    return DYNMODEL_OK;
}
