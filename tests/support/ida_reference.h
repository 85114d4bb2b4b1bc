/* ida_reference.h -- the reference solution of the dynamic models' DAE by SUNDIALS IDA
 * (variable order BDF, tight tolerance): θ(t) prescribed by a caller function, unknowns
 * the plate centre p, its velocity v and the reaction forces λ. Not cyclic code: it
 * allocates; the tests, the figures and later the plant simulation use it.
 *
 * Formulation (index 1, Baumgarte-stabilised), y = (p, v, λ), all residuals zero:
 *     p' − v                                          (3, differential)
 *     M_pp v' + M_pθ θ̈ + h_p − Φ_pᵀ λ                  (3, differential in v)
 *     Φ_p v' + Φ_θ θ̈ + (Φ_q q̇)_q q̇ + 2αΦ̇ + β²Φ         (3, algebraic in λ)
 * The matrix [M_pp −Φ_pᵀ; Φ_p 0] is regular away from Φ_p singularities, so λ is an
 * index-1 algebraic variable and IDA solves it without the index-3 ill-conditioning; the
 * stabilisation terms vanish on the exact solution (Φ ≡ 0) and only damp the drift of the
 * acceleration-level constraint, which the tight tolerance keeps tiny anyway. */
#ifndef IDA_REFERENCE_H
#define IDA_REFERENCE_H

#include "robot/robot_param.h"
#include "robot/dynmodel.h"

/* θ, θ̇, θ̈ of the four axes at time t; returns 0, or nonzero when t is outside the
 * motion (IDA then retries a smaller step or fails). */
typedef int (*IdaJointFn)(void *ctx, double t, double theta[4], double dtheta[4],
                          double ddtheta[4]);

typedef struct IdaReferenceConfig {
    double rtol;    /* relative tolerance */
    double atol_p;  /* m, absolute tolerance on p and, per second, on v (λ is algebraic and
                       left out of the error test; its atol only scales Newton's norm) */
    double alpha;   /* 1/s, Baumgarte damping of the reference (0 = none) */
    double beta;    /* 1/s, Baumgarte stiffness */
    double hmax;    /* s, largest internal step, 0 = IDA's choice */
} IdaReferenceConfig;

/* rtol 1e-11, atol_p 1e-12 m, α = β = 20/s, hmax 0: the "tight tolerance" reference
 * (agrees with the exact model to ~1e-11 of peak torque on the thesis moves). */
void ida_reference_config_default(IdaReferenceConfig *cfg);

typedef struct IdaReference IdaReference;

/* Starts at t0 from the consistent state (p0, v0) (e.g. from dynmodel_initial). Returns NULL
 * on allocation or set-up failure. P and ctx must outlive the integrator. */
IdaReference *ida_reference_create(const RobotParameter *P, IdaJointFn joint, void *ctx,
                                   double t0, const double p0[3], const double v0[3],
                                   const IdaReferenceConfig *cfg);

/* Integrates to tout (> the current time) and evaluates the model there: torques, λ,
 * p̈ and |Φ| in *out, the state in p and v (either may be NULL). Returns 0, or the IDA
 * flag (< 0) / a DynModelStatus (> 0) of the failure. */
int ida_reference_advance(IdaReference *r, double tout, DynModelOutput *out, double p[3],
                          double v[3]);

/* Internal steps and residual evaluations so far (for the benchmark). */
long ida_reference_steps(const IdaReference *r);
long ida_reference_residual_calls(const IdaReference *r);

void ida_reference_destroy(IdaReference *r);

#endif
