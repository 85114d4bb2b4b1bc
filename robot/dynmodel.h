/* dynmodel.h -- the per-step drivers of the generated dynamic models: DynModel1 (thesis
 * "NeWmoving": one explicit Euler step of the index-reduced DAE, optional Baumgarte
 * stabilisation) and DynModel2 ("NewDynamic": the same with projection onto the position
 * and velocity constraints, CONITER / CONTOL), and Initial (a consistent state at a pose).
 *
 * The model (shared/MODEL.md, redundant coordinates q = (θ1..θ4, p)) is kinematically
 * driven: θ, θ̇, θ̈ of the four axes are inputs. The state the models integrate is the
 * plate centre p and its velocity ṗ (base frame {R}); the reaction forces λ are the
 * multipliers of the closure constraints Φ_i = |B_i − E_i(θ_i)|² − l3² (unit N/m: the
 * force along forearm pair i is 2·λ_i·l3). One call:
 *   1. (DynModel2 only) Newton projection of p onto Φ(θ, p) = 0, at most CONITER
 *      iterations or until |Φ| < CONTOL, then ṗ onto Φ_p ṗ = −Φ_θ θ̇;
 *   2. p̈ from Φ_p p̈ = −Φ_θ θ̈ − (Φ_q q̇)_q q̇ − 2αΦ̇ − β²Φ (α = β = 0: no stabilisation),
 *      λ from the p rows of M q̈ + h = Q + Φ_qᵀλ, the four motor torques from its θ rows;
 *   3. explicit Euler: p += h·ṗ, ṗ += h·p̈ (the state then belongs to the next cycle).
 * The projection of step 1 acts on the state the previous call's Euler step predicted:
 * it needs θ of the new cycle, so it opens the next call.
 *
 * Cyclic code: no allocation, bounded loops, a status instead of a NaN. */
#ifndef DYNMODEL_H
#define DYNMODEL_H

#include "robot/robot_param.h"

typedef enum DynModelStatus {
    DYNMODEL_OK = 0,
    DYNMODEL_BAD_INPUT,       /* a non-finite θ, θ̇ or θ̈ (state left untouched) */
    DYNMODEL_BAD_CONFIG,      /* step, α, β, CONITER, CONTOL or the bound out of range */
    DYNMODEL_BAD_PARAM,       /* a parameter the model divides by is not finite and > 0,
                                 or any parameter is NaN / infinite (state untouched) */
    DYNMODEL_NOT_INITIALISED, /* no consistent state yet: call dynmodel_initial first */
    DYNMODEL_SINGULAR,        /* the constraint Jacobian Φ_p is singular (state untouched) */
    DYNMODEL_OUT_OF_RANGE,    /* the 4th-axis shaft length leaves its valid range (for a
                                 drifted DynModel1 state: a divergence), or Initial found
                                 no closed-form pose for θ */
    DYNMODEL_DIVERGED,        /* |Φ| above the bound or a non-finite result: sticky until
                                 the next dynmodel_initial */
    DYNMODEL_NOT_CONVERGED    /* DynModel2: CONITER iterations left |Φ| >= CONTOL; a
                                 warning, the torques are still published (valid = 1) */
} DynModelStatus;

const char *dynmodel_status_str(DynModelStatus s);

/* Set at run time (thesis 12.1 could only set them before export). */
typedef struct DynModelConfig {
    double h;            /* s, Euler step = the cycle of the task class running the model */
    double alpha;        /* 1/s, Baumgarte damping, 0 = off */
    double beta;         /* 1/s, Baumgarte stiffness, 0 = off */
    int coniter;         /* DynModel2: maximum Newton iterations per step (CONITER), 0..100 */
    double contol;       /* DynModel2: m², stop projecting when |Φ| < CONTOL */
    double residual_max; /* m², |Φ| above this means the model diverged */
} DynModelConfig;

/* The thesis' CONITER = 3; CONTOL tighter than its 1e-5 because our Φ is in m²: 1e-10 m²
 * is a forearm length error of Φ/(2·l3) ≈ 6e-11 m. The divergence bound 0.05 m² (≈ 3 cm of
 * forearm length) lies above what DynModel1 reaches on the thesis moves at 3.2 ms (PTP
 * ≤ 0.029 m², the first 0.5 s of the circle 0.045 m²; torque error ≤ 1.1 % of peak) and
 * below the 0.1 m² of 10 s on the circle at 0.4 ms (torque error 0.1 N m, 2.3 % of peak);
 * at 3.2 ms that run leaves the shaft's range after 6.5 s (`make figures`). */
#define DYNMODEL_DEFAULT_CONITER 3
#define DYNMODEL_DEFAULT_CONTOL 1e-10
#define DYNMODEL_DEFAULT_RESIDUAL_MAX 0.05

void dynmodel_config_default(DynModelConfig *cfg, double h);

/* The integrated state: plate centre and velocity, plus the last reaction forces. */
typedef struct DynModelState {
    double p[3];      /* m, plate centre in {R} */
    double dp[3];     /* m/s */
    double lambda[3]; /* N/m, multipliers of Φ from the last evaluation */
    int initialised;  /* set by dynmodel_initial */
    int diverged;     /* sticky DYNMODEL_DIVERGED */
    long steps;       /* calls since dynmodel_initial */
} DynModelState;

typedef struct DynModelOutput {
    double tau[4];    /* N m, motor-side torques (MODEL.md sign: positive drives θ up) */
    double lambda[3]; /* N/m */
    double ddp[3];    /* m/s², plate acceleration of the DAE */
    double residual;  /* m², |Φ| (2-norm) at the state the torques were computed from */
    int iterations;   /* DynModel2: Newton iterations done this call */
    int valid;        /* 1: the torques may be published; 0: they are zero, do not use */
} DynModelOutput;

/* One DynModel1 cycle (generated delta_dynmodel1_step + status). Inputs θ, θ̇, θ̈ [4] (rad,
 * rad/s, rad/s²) of this cycle. On any status but OK the state is left as it was (a
 * divergence marks it diverged) and out->valid = 0 with zero torques. */
DynModelStatus dynmodel1_cycle(const RobotParameter *P, const DynModelConfig *cfg,
                               DynModelState *s, const double theta[4],
                               const double dtheta[4], const double ddtheta[4],
                               DynModelOutput *out);

/* One DynModel2 cycle: projection (generated delta_dynmodel2_project,
 * delta_jacobian_velocity), then the DynModel1 step. NOT_CONVERGED still publishes
 * (valid = 1). */
DynModelStatus dynmodel2_cycle(const RobotParameter *P, const DynModelConfig *cfg,
                               DynModelState *s, const double theta[4],
                               const double dtheta[4], const double ddtheta[4],
                               DynModelOutput *out);

/* Initial (thesis 4.2, at any pose): p from the closed-form forward kinematics polished
 * by Newton on the generated Φ to rounding level, ṗ = J θ̇ (generated Jacobian), λ at
 * rest from the static equilibrium (generated delta_initial_rest), else from the dynamics, so
 * either model starts consistent, also after a parameter edit. out (may be NULL) gets
 * the torques of that state. Errors: BAD_INPUT, BAD_PARAM, OUT_OF_RANGE, SINGULAR. */
DynModelStatus dynmodel_initial(const RobotParameter *P, DynModelState *s,
                                const double theta[4], const double dtheta[4],
                                const double ddtheta[4], DynModelOutput *out);

/* The algebraic part of one step without a state change: p̈, λ, torques and |Φ| at
 * (θ, θ̇, θ̈, p, ṗ) with Baumgarte α, β; the IDA reference evaluates its solution with it.
 * Errors: BAD_PARAM, SINGULAR, OUT_OF_RANGE, DIVERGED (a non-finite result). */
DynModelStatus dynmodel_evaluate(const RobotParameter *P, double alpha, double beta,
                                 const double theta[4], const double dtheta[4],
                                 const double ddtheta[4], const double p[3],
                                 const double dp[3], DynModelOutput *out);

#endif
