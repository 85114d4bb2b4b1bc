/* robot_plant.c -- the simulated robot: M_theta ddtheta + b = r (k_t i - tau_f - tau_brake)
 * per axis, integrated by SUNDIALS (ARKODE's explicit Runge-Kutta, or CVODE Adams as the
 * reference), with each axis in one of four modes: sliding, stuck (Coulomb friction and
 * brake hold it: no creep), or resting against its lower / upper end stop. Mode changes are
 * found by the integrator's root finding and resolved exactly at the root, so friction
 * neither chatters nor creeps. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include "generated/delta_model.h"
#include "twin/plant_vector.h"
#include "twin/robot_plant.h"
#include "robot/dynamics.h"

/* CVODE's tolerances (arm side) scale with rtol: atol rtol / 10 rad, rtol x 10 rad/s. The
 * drive sees the motor angle through a resolver (16384 counts per turn: 3.8e-4 rad motor
 * side, 1.7e-5 rad arm side with r = 22): at the default rtol 1e-9, atol 1e-10 rad is five
 * decades below a count. */
#define PLANT_MAX_STEPS 50     /* CVODE steps per call (at most 6 measured): bounded work */
#define PLANT_ERK_MAX_STEPS 400 /* ERK steps per call: PLANT_DT_MAX / PLANT_ERK_H = 200, x 2 */
#define PLANT_MAX_EVENTS 16    /* mode changes per call; more is chatter -> PLANT_SOLVER */
#define NROOTS (3 * PLANT_AXES)

/* Solver choice. The plant is not stiff: its fastest eigenvalues are the viscous friction
 * r^2 (FrictionTorque1 / FrictionSpeed1) / M_theta ~ 4 1/s and the gravity swing ~ 10 rad/s.
 * The twin calls it every 50 us current-loop sample with new currents: the right-hand side
 * jumps at every call. That decides the integrator:
 *  - ERK (the default): a one-step method keeps no history, so a jump costs nothing; one
 *    step of Kutta's 3rd-order Runge-Kutta (3 right-hand sides) per call of 50 us, with
 *    h |lambda| < 1e-3 and speeds ~10 rad/s arm side, has a local error ~ h^4 |d^4 theta|
 *    / 24 ~ 1e-15 rad; measured against the CVODE reference at rtol 1e-12 in closed loop
 *    over the 9.6 moves: tests/twin/test_twin_plant_convergence.c. Fixed steps, no error
 *    estimate: the work per call is fixed (bounded, as cyclic code must be).
 *  - CVODE (the reference, and the plant before): Adams-Moulton with fixed-point iteration
 *    (no Jacobian; a dense Newton solver measured 2x the cost). A multistep history does
 *    not survive a jump of the right-hand side: a call whose held currents or brakes differ
 *    from the last call's re-starts CVODE (CVodeReInit, order 1, its own first step):
 *    continuing across such a jump measured 2.5e-6 rad off an RK4 reference after 0.2 s,
 *    the re-start 6e-9 rad (tests/twin/test_plant_reference.c). So in the twin every call
 *    re-starts: ~6 right-hand sides and 2.6 steps per call (make bench-closed-loop).
 * Mode changes re-start either: there the right-hand side itself changes. */

typedef enum AxisMode { MODE_SLIP = 0, MODE_STICK, MODE_STOP_LO, MODE_STOP_HI } AxisMode;

struct RobotPlant {
    PlantParams pp;
    double r[PLANT_AXES];        /* gear ratios */
    double coulomb[PLANT_AXES];  /* N m motor side: FrictionCoulomb axes 1-3, 0 axis 4 */
    double lo[PLANT_AXES], hi[PLANT_AXES]; /* end stops [rad] */
    /* inputs held over the step */
    double tau_m[PLANT_AXES];    /* k_t,true * current [N m] motor side */
    int brake[PLANT_AXES];
    /* state */
    double t;
    double y[2 * PLANT_AXES];    /* theta [rad], dtheta [rad/s], arm side */
    AxisMode mode[PLANT_AXES];
    int dir[PLANT_AXES];         /* sliding direction +-1 (sign of dtheta while sliding) */
    int release[PLANT_AXES];     /* a lock's margin root fired: let the axis go */
    int need_reinit;
    int failed;                  /* the last call failed from rest; pose and inputs kept */
    PlantStats stats;
    /* The last dynamics() evaluation and what it depends on: a call settles the modes, then
     * the integrator checks its roots and takes its first stage, all at the same state with
     * the same locks (with an axis at rest, three evaluations of one result). */
    struct {
        int valid, rc;
        double y[2 * PLANT_AXES], tau_m[PLANT_AXES];
        int locked[PLANT_AXES], brake[PLANT_AXES], dir[PLANT_AXES];
        double acc[PLANT_AXES], H[PLANT_AXES];
    } memo;
    /* SUNDIALS: ark (ERKStep) or cvode, by pp.integrator */
    SUNContext ctx;
    void *cvode, *ark;
    void *ark_free;              /* the same ERK without root functions: the fast path */
    ARKodeButcherTable table;
    double h;                    /* s: the ERK's fixed step in force */
    N_Vector nv_y, nv_abstol;
    SUNNonlinearSolver NLS;
};

const char *plant_status_str(PlantStatus s)
{
    switch (s) {
    case PLANT_OK: return "ok";
    case PLANT_END_STOP: return "end stop reached";
    case PLANT_SOLVER: return "plant solver failure";
    case PLANT_BAD_INPUT: return "bad input";
    }
    return "unknown status";
}

/* Static friction limit of axis i, motor side [N m]: Coulomb plus the brake when closed.
 * Static = kinetic Coulomb level: MODEL.md's law has no Stribeck peak. */
static double hold_limit(const RobotPlant *pl, int i)
{
    return pl->coulomb[i] + (pl->brake[i] ? pl->pp.brake_torque[i] : 0.0);
}

/* Friction of a sliding axis, motor side [N m], opposing dir: dir * (Coulomb + brake) plus
 * the speed-dependent part of dyn_friction (odd and linear through 0, so smooth). */
static double slide_friction(const RobotPlant *pl, int i, double omega_m)
{
    double f = pl->dir[i] * hold_limit(pl, i);
    if (i < 3 && omega_m != 0.0) {
        const RobotParameter *P = &pl->pp.robot;
        f += dyn_friction(P, omega_m) - (omega_m > 0.0 ? P->FrictionCoulomb : -P->FrictionCoulomb);
    }
    return f;
}

/* Solves M x = rhs in place, all four axes free: the Cholesky factorisation of
 * solve_free with constant bounds, the common case while the robot moves (24 times a bus
 * cycle). GCC does not unroll it at -O2 by itself: the pragmas do (a third of
 * evaluate()'s instructions; the same operations in the same order, so the same bits). */
static int solve4(const double M[16], double x[PLANT_AXES])
{
    double L[16], z[PLANT_AXES];
    int i, j, k;
    #pragma GCC unroll 4
    for (i = 0; i < 4; i++)
        #pragma GCC unroll 4
        for (j = 0; j <= i; j++) {
            double s = M[4 * i + j];
            #pragma GCC unroll 4
            for (k = 0; k < j; k++)
                s -= L[4 * i + k] * L[4 * j + k];
            if (i == j) {
                if (!(s > 0.0))
                    return -1;
                L[4 * i + i] = sqrt(s);
            } else {
                L[4 * i + j] = s / L[4 * j + j];
            }
        }
    #pragma GCC unroll 4
    for (i = 0; i < 4; i++) {
        double s = x[i];
        #pragma GCC unroll 4
        for (k = 0; k < i; k++)
            s -= L[4 * i + k] * z[k];
        z[i] = s / L[4 * i + i];
    }
    #pragma GCC unroll 4
    for (i = 3; i >= 0; i--) {
        double s = z[i];
        #pragma GCC unroll 4
        for (k = i + 1; k < 4; k++)
            s -= L[4 * k + i] * x[k];
        x[i] = s / L[4 * i + i];
    }
    return 0;
}

/* Solves A x = rhs in place for the free axes (mask[i] = 1), A symmetric positive definite
 * (M_theta restricted to them): Cholesky, n <= 4. Returns -1 if not positive definite. */
static int solve_free(const double M[16], const int free_ax[PLANT_AXES], double x[PLANT_AXES])
{
    int idx[PLANT_AXES], n = 0, i, j, k;
    double L[16], z[PLANT_AXES];
    for (i = 0; i < PLANT_AXES; i++)
        if (free_ax[i])
            idx[n++] = i;
    for (i = 0; i < n; i++)
        for (j = 0; j <= i; j++) {
            double s = M[4 * idx[i] + idx[j]];
            for (k = 0; k < j; k++)
                s -= L[4 * i + k] * L[4 * j + k];
            if (i == j) {
                if (!(s > 0.0))
                    return -1;
                L[4 * i + i] = sqrt(s);
            } else {
                L[4 * i + j] = s / L[4 * j + j];
            }
        }
    for (i = 0; i < n; i++) {
        double s = x[idx[i]];
        for (k = 0; k < i; k++)
            s -= L[4 * i + k] * z[k];
        z[i] = s / L[4 * i + i];
    }
    for (i = n - 1; i >= 0; i--) {
        double s = z[i];
        for (k = i + 1; k < n; k++)
            s -= L[4 * k + i] * z[k];
        z[i] = s / L[4 * i + i];
    }
    for (i = 0; i < PLANT_AXES; i++)
        if (!free_ax[i])
            x[i] = 0.0;
    for (i = 0; i < n; i++)
        x[idx[i]] = z[i];
    return 0;
}

/* The dynamics with the axes of `locked` held at rest: accelerations acc (0 for locked
 * axes) and, for the locked axes (0 for the others), the torque H [N m arm side] the lock
 * must take up: the
 * net torque on the axis without its friction and brake (positive pushes theta up).
 * Sliding axes carry their friction. Returns 0, or -1 when the model refuses the state. */
static int evaluate(RobotPlant *pl, const double y[8], const int locked[PLANT_AXES],
                    double acc[PLANT_AXES], double H[PLANT_AXES])
{
    double M[16], b[4], p[3], th[4], dth[4], tau[4];
    int free_ax[PLANT_AXES], i, j, nlocked = 0;
    pl->stats.rhs_evals++;
    for (i = 0; i < PLANT_AXES; i++) {
        th[i] = y[i];
        dth[i] = locked[i] ? 0.0 : y[4 + i];
        free_ax[i] = !locked[i];
        nlocked += locked[i] != 0;
    }
    /* The generated kernel itself (dyn_theta_model's checks of the inputs and parameters are
     * plant_create's, and the non-finite outputs are caught below): with the 4th-axis
     * shaft range on its plate centre, as dyn_theta_model. */
    if (delta_theta_model(&pl->pp.robot, th, dth, M, b, p) != DELTA_OK ||
        !dyn_shaft_in_range(&pl->pp.robot, p))
        return -1;
    for (i = 0; i < PLANT_AXES; i++) {
        double fr = locked[i] ? 0.0 : slide_friction(pl, i, pl->r[i] * dth[i]);
        tau[i] = pl->r[i] * (pl->tau_m[i] - fr);
        acc[i] = tau[i] - b[i];
    }
    if ((nlocked ? solve_free(M, free_ax, acc) : solve4(M, acc)) != 0)
        return -1;
    for (i = 0; i < PLANT_AXES; i++) {
        double s = 0.0;
        if (!locked[i]) {
            H[i] = 0.0;
            continue;
        }
        for (j = 0; j < PLANT_AXES; j++)
            s += M[4 * i + j] * acc[j];
        H[i] = tau[i] - b[i] - s;
    }
    for (i = 0; i < PLANT_AXES; i++)
        if (!isfinite(acc[i]) || !isfinite(H[i]))
            return -1;
    return 0;
}

/* evaluate() through the one-entry memo: the same state, locks and inputs give the same
 * result bit for bit, so it is reused (H always computed: 16 products). */
static int dynamics(RobotPlant *pl, const double y[8], const int locked[PLANT_AXES],
                    double acc[PLANT_AXES], double H[PLANT_AXES])
{
    int hit = pl->memo.valid && memcmp(pl->memo.y, y, sizeof pl->memo.y) == 0 &&
              memcmp(pl->memo.locked, locked, sizeof pl->memo.locked) == 0 &&
              memcmp(pl->memo.tau_m, pl->tau_m, sizeof pl->memo.tau_m) == 0 &&
              memcmp(pl->memo.brake, pl->brake, sizeof pl->memo.brake) == 0 &&
              memcmp(pl->memo.dir, pl->dir, sizeof pl->memo.dir) == 0;
    if (!hit) {
        pl->memo.rc = evaluate(pl, y, locked, pl->memo.acc, pl->memo.H);
        memcpy(pl->memo.y, y, sizeof pl->memo.y);
        memcpy(pl->memo.locked, locked, sizeof pl->memo.locked);
        memcpy(pl->memo.tau_m, pl->tau_m, sizeof pl->memo.tau_m);
        memcpy(pl->memo.brake, pl->brake, sizeof pl->memo.brake);
        memcpy(pl->memo.dir, pl->dir, sizeof pl->memo.dir);
        pl->memo.valid = 1;
    }
    memcpy(acc, pl->memo.acc, sizeof pl->memo.acc);
    if (H)
        memcpy(H, pl->memo.H, sizeof pl->memo.H);
    return pl->memo.rc;
}

static void locked_mask(const RobotPlant *pl, int locked[PLANT_AXES])
{
    int i;
    for (i = 0; i < PLANT_AXES; i++)
        locked[i] = pl->mode[i] != MODE_SLIP;
}

static int rhs(sunrealtype t, N_Vector yv, N_Vector ydotv, void *user)
{
    RobotPlant *pl = user;
    const double *y = NV_DATA_S(yv); /* serial vectors: no call through the ops table */
    double *yd = NV_DATA_S(ydotv), acc[PLANT_AXES];
    int locked[PLANT_AXES], i;
    (void)t;
    locked_mask(pl, locked);
    if (dynamics(pl, y, locked, acc, NULL) != 0) {
        /* Unrecoverable: a smaller step would creep up to the edge of the model's range in
         * hundreds of tiny steps (measured 1.1 ms per call); the call fails at once and the
         * robot stops at its last good pose (plant_step). */
        return -1;
    }
    for (i = 0; i < PLANT_AXES; i++) {
        yd[i] = locked[i] ? 0.0 : y[4 + i];
        yd[4 + i] = acc[i];
    }
    return 0;
}

/* By how much the lock of axis i is exceeded (> 0: it breaks), arm side [N m]. A stop
 * takes any push into it; it lets go when the pull away exceeds the friction. */
static double lock_excess(const RobotPlant *pl, int i, double H)
{
    double lim = pl->r[i] * hold_limit(pl, i);
    switch (pl->mode[i]) {
    case MODE_STOP_LO: return H - lim;
    case MODE_STOP_HI: return -H - lim;
    default: return fabs(H) - lim;
    }
}

/* Root functions, each falling through zero at its event: sliding axis: dir * dtheta
 * (comes to rest; only where friction can hold it); stuck / stopped axis: the margin of
 * its lock; and the distance to each end stop of a sliding axis. */
static int roots(sunrealtype t, N_Vector yv, sunrealtype *g, void *user)
{
    RobotPlant *pl = user;
    const double *y = NV_DATA_S(yv);
    double acc[PLANT_AXES], H[PLANT_AXES];
    int locked[PLANT_AXES], any = 0, i;
    (void)t;
    locked_mask(pl, locked);
    for (i = 0; i < PLANT_AXES; i++)
        any |= locked[i];
    if (any && dynamics(pl, y, locked, acc, H) != 0)
        return 1;
    for (i = 0; i < PLANT_AXES; i++) {
        if (locked[i]) {
            g[i] = -lock_excess(pl, i, H[i]);
            g[4 + i] = g[8 + i] = 1.0;
        } else {
            g[i] = hold_limit(pl, i) > 0.0 ? pl->dir[i] * y[4 + i] : 1.0;
            g[4 + i] = y[i] - pl->lo[i];
            g[8 + i] = pl->hi[i] - y[i];
        }
    }
    return 0;
}

static int sign_of(double v)
{
    return v > 0.0 ? 1 : v < 0.0 ? -1 : 0;
}

/* Settles the modes at the current state and inputs. Candidates for a lock: axes stuck or
 * stopped, and sliding axes at rest (dtheta exactly 0) that friction could hold. All are
 * locked, and the one whose lock is exceeded most is let go, until every lock holds (at
 * most four rounds: the usual active-set rule for coupled stick-slip). A released axis
 * slides the way its net torque pushes. Returns 0 or -1 when the model refuses the state. */
static int resolve_modes(RobotPlant *pl)
{
    int locked[PLANT_AXES], round, i;
    double acc[PLANT_AXES], H[PLANT_AXES];
    for (i = 0; i < PLANT_AXES; i++) {
        locked[i] = pl->mode[i] != MODE_SLIP ||
                    (pl->y[4 + i] == 0.0 && hold_limit(pl, i) > 0.0);
    }
    for (round = 0; round <= PLANT_AXES; round++) {
        int worst = -1, any = 0;
        double worst_ex = 0.0;
        for (i = 0; i < PLANT_AXES; i++)
            any |= locked[i];
        if (!any)
            break;
        if (dynamics(pl, pl->y, locked, acc, H) != 0)
            return -1;
        for (i = 0; i < PLANT_AXES; i++) {
            AxisMode m = pl->mode[i];
            double ex;
            if (!locked[i])
                continue;
            if (m == MODE_SLIP)
                pl->mode[i] = MODE_STICK; /* judged as a stick candidate */
            ex = lock_excess(pl, i, H[i]);
            pl->mode[i] = m;
            /* At a margin root the excess is zero to the root tolerance: it breaks. */
            if (pl->release[i] && !(ex > 0.0))
                ex = 1e-300;
            if (ex > worst_ex) {
                worst_ex = ex;
                worst = i;
            }
        }
        if (worst < 0)
            break;
        locked[worst] = 0;
        pl->stats.slip_events++; /* it was at rest: it breaks loose (or turns round) */
        pl->need_reinit = 1;
        pl->mode[worst] = MODE_SLIP;
        pl->dir[worst] = sign_of(H[worst]) ? sign_of(H[worst]) : 1;
        pl->y[4 + worst] = 0.0;
    }
    for (i = 0; i < PLANT_AXES; i++)
        pl->release[i] = 0;
    for (i = 0; i < PLANT_AXES; i++)
        if (locked[i] && pl->mode[i] == MODE_SLIP) {
            pl->mode[i] = MODE_STICK;
            pl->y[4 + i] = 0.0;
            pl->stats.stick_events++;
            pl->need_reinit = 1;
        }
    return 0;
}

/* At a root: stop the axes that reached an end stop, bring to rest those that crossed
 * dtheta = 0, then settle every mode. *hit: the first axis that hit a stop, or kept. */
static int handle_roots(RobotPlant *pl, const int found[NROOTS], int *hit)
{
    int i;
    for (i = 0; i < PLANT_AXES; i++) {
        if (pl->mode[i] != MODE_SLIP) {
            pl->release[i] = found[i] != 0; /* a lock's margin ran out */
            continue;
        }
        if (found[4 + i] || found[8 + i]) {
            int upper = found[8 + i] != 0;
            pl->y[i] = upper ? pl->hi[i] : pl->lo[i];
            pl->y[4 + i] = 0.0;
            pl->mode[i] = upper ? MODE_STOP_HI : MODE_STOP_LO;
            pl->stats.end_stop_hits++;
            if (*hit < 0)
                *hit = i;
        } else if (found[i]) {
            pl->y[4 + i] = 0.0;
        }
    }
    pl->need_reinit = 1;
    return resolve_modes(pl);
}

static int reinit(RobotPlant *pl)
{
    memcpy(N_VGetArrayPointer(pl->nv_y), pl->y, sizeof pl->y);
    pl->need_reinit = 0;
    pl->stats.solver_resets++;
    if (pl->ark)
        return ERKStepReset(pl->ark, pl->t, pl->nv_y) == ARK_SUCCESS ? 0 : -1;
    return CVodeReInit(pl->cvode, pl->t, pl->nv_y) == CV_SUCCESS ? 0 : -1;
}

/* The ERK fast path, the same step without root finding (ARKODE's root checks before and
 * after every step cost as much as a right-hand side): only when every axis slides, where
 * the root functions depend on the state alone (no dynamics), and none is at or below zero
 * at the start. Afterwards their signs at the end are checked: a root function that fell
 * through zero means an event inside the step, and the step is done again with root
 * finding from the same state (the same arithmetic up to the root). 1: done (one step to
 * tout, of pl->h); 0: not taken or an event (y, t untouched). */
static int advance_free(RobotPlant *pl, double tout)
{
    double g0[NROOTS], g1[NROOTS], y0[2 * PLANT_AXES], *yv = N_VGetArrayPointer(pl->nv_y);
    sunrealtype tr;
    int i;
    for (i = 0; i < PLANT_AXES; i++)
        if (pl->mode[i] != MODE_SLIP)
            return 0;
    memcpy(y0, yv, sizeof y0);
    if (roots(pl->t, pl->nv_y, g0, pl) != 0)
        return 0;
    for (i = 0; i < NROOTS; i++)
        if (!(g0[i] > 0.0))
            return 0;
    /* ARK_ONE_STEP returns the step's own solution (ARK_NORMAL would interpolate it to
     * tout once more); the step of h ends at tout. */
    if (ERKStepReset(pl->ark_free, pl->t, pl->nv_y) != ARK_SUCCESS ||
        ERKStepSetFixedStep(pl->ark_free, pl->h) != ARK_SUCCESS ||
        ERKStepEvolve(pl->ark_free, tout, pl->nv_y, &tr, ARK_ONE_STEP) < 0 ||
        roots(tout, pl->nv_y, g1, pl) != 0) {
        memcpy(yv, y0, sizeof y0);
        return 0;
    }
    for (i = 0; i < NROOTS; i++)
        if (!(g1[i] > 0.0)) {
            memcpy(yv, y0, sizeof y0); /* an event in the step: root finding locates it */
            return 0;
        }
    return 1;
}

/* One integration towards tout (never past it: the inputs change there). *rc: 0 at tout,
 * 1 at a root (*tret), -1 on failure; *nst the internal steps it took. */
static void advance(RobotPlant *pl, double tout, double *tret, int *rc, long *nst)
{
    long n0 = 0, n1 = 0;
    sunrealtype tr = pl->t;
    int r;
    *rc = -1;
    *nst = 0;
    if (pl->ark) {
        /* One step of h to tout (step_end), from the state of the call (modes and events
         * may have changed pl->y since the last step) */
        double h = tout - pl->t;
        pl->h = h;
        memcpy(N_VGetArrayPointer(pl->nv_y), pl->y, sizeof pl->y);
        if (advance_free(pl, tout)) {
            *tret = tout;
            *rc = 0;
            *nst = 1;
            return;
        }
        /* Every step from a reset (see step_end): the rooted instance too. */
        if (reinit(pl) != 0 || ERKStepSetFixedStep(pl->ark, h) != ARK_SUCCESS)
            return;
        if (ERKStepSetStopTime(pl->ark, tout) != ARK_SUCCESS)
            return;
        ERKStepGetNumSteps(pl->ark, &n0);
        r = ERKStepEvolve(pl->ark, tout, pl->nv_y, &tr, ARK_NORMAL);
        ERKStepGetNumSteps(pl->ark, &n1);
        *rc = r < 0 ? -1 : r == ARK_ROOT_RETURN ? 1 : 0;
    } else {
        if (CVodeSetStopTime(pl->cvode, tout) != CV_SUCCESS)
            return;
        CVodeGetNumSteps(pl->cvode, &n0);
        r = CVode(pl->cvode, tout, pl->nv_y, &tr, CV_NORMAL);
        CVodeGetNumSteps(pl->cvode, &n1);
        *rc = r < 0 ? -1 : r == CV_ROOT_RETURN ? 1 : 0;
    }
    *tret = tr;
    *nst = n1 - n0;
}

static int root_info(RobotPlant *pl, int found[NROOTS])
{
    if (pl->ark)
        return ERKStepGetRootInfo(pl->ark, found) == ARK_SUCCESS ? 0 : -1;
    return CVodeGetRootInfo(pl->cvode, found) == CV_SUCCESS ? 0 : -1;
}

static int all_locked(const RobotPlant *pl)
{
    int i;
    for (i = 0; i < PLANT_AXES; i++)
        if (pl->mode[i] == MODE_SLIP)
            return 0;
    return 1;
}

static int inputs_ok(const double current[PLANT_AXES], const int brake[PLANT_AXES], double dt)
{
    int i;
    if (!current || !brake || !(dt > 0.0) || !(dt <= PLANT_DT_MAX))
        return 0;
    for (i = 0; i < PLANT_AXES; i++)
        if (!isfinite(current[i]))
            return 0;
    return 1;
}

/* The end of the next ERK step towards tout: the first of the equal steps of at most
 * PLANT_ERK_H that end at tout. The ERK takes one step per advance, each from a reset:
 * ARKODE 6.4 starts a step that follows one of its own with the last stage's right-hand
 * side as the first (the first-same-as-last shortcut, wrong for Kutta's method, whose last
 * stage is not at the step's end: order 2). Measured before: 200 us calls 1.2e-9 rad off
 * the same 50 us steps taken one call each after 0.1 s (test_plant_motion); the rooted
 * instance also continued so across calls whose inputs had not changed. CVODE goes to
 * tout in one advance. */
static double step_end(const RobotPlant *pl, double tout)
{
    double n;
    if (!pl->ark)
        return tout;
    n = ceil((tout - pl->t) / PLANT_ERK_H - 1e-9);
    return n > 1.0 ? pl->t + (tout - pl->t) / n : tout;
}

/* Integrates from pl->t to tout through the events; 0, or -1 on failure. Bounded: at most
 * PLANT_DT_MAX / PLANT_ERK_H steps plus PLANT_MAX_EVENTS events. */
static int integrate(RobotPlant *pl, double tout, int *hit)
{
    int events = 0;
    while (pl->t < tout) {
        double tret, tstep;
        int rc, found[NROOTS];
        long nst;
        if (all_locked(pl)) {
            pl->t = tout; /* nothing moves and the inputs are held: exact */
            pl->need_reinit = 1;
            return 0;
        }
        /* the ERK resets in advance(), only the instance that takes the step */
        if (!pl->ark && pl->need_reinit && reinit(pl) != 0)
            return -1;
        tstep = step_end(pl, tout);
        advance(pl, tstep, &tret, &rc, &nst);
        pl->stats.solver_steps += nst;
        if (nst > pl->stats.max_solver_steps)
            pl->stats.max_solver_steps = nst;
        if (rc < 0)
            return -1;
        memcpy(pl->y, N_VGetArrayPointer(pl->nv_y), sizeof pl->y);
        pl->t = rc == 1 ? tret : tstep;
        if (rc == 1) {
            if (++events > PLANT_MAX_EVENTS)
                return -1;
            if (root_info(pl, found) != 0)
                return -1;
            if (handle_roots(pl, found, hit) != 0)
                return -1;
        }
    }
    return 0;
}

static int state_finite(const double y[8])
{
    int i;
    for (i = 0; i < 8; i++)
        if (!isfinite(y[i]))
            return 0;
    return 1;
}

PlantStatus plant_step(RobotPlant *pl, const double current[PLANT_AXES],
                       const int brake_closed[PLANT_AXES], double dt, int *axis)
{
    double y_save[8], t_save;
    AxisMode mode_save[PLANT_AXES];
    int dir_save[PLANT_AXES], hit = -1, changed = 0, i;
    if (axis)
        *axis = -1;
    if (!pl || !inputs_ok(current, brake_closed, dt))
        return PLANT_BAD_INPUT;
    memcpy(y_save, pl->y, sizeof y_save);
    memcpy(mode_save, pl->mode, sizeof mode_save);
    memcpy(dir_save, pl->dir, sizeof dir_save);
    t_save = pl->t;
    for (i = 0; i < PLANT_AXES; i++) {
        double tau = pl->pp.torque_constant[i] * current[i];
        int brake = brake_closed[i] != 0;
        /* The held inputs jump here: CVODE's history (Nordsieck array) belongs to the old
         * ones, so it starts afresh (see "Solver choice"). */
        if (tau != pl->tau_m[i] || brake != pl->brake[i])
            changed = 1;
        pl->tau_m[i] = tau;
        pl->brake[i] = brake;
    }
    /* The plant is deterministic: a failed call from rest fails again with the same inputs
     * (so a robot stuck at the edge of the model costs nothing per call). */
    if (pl->failed && !changed)
        return PLANT_SOLVER;
    pl->need_reinit |= changed;
    /* A sliding axis slides the way it moves. Where its friction is zero (axis 4 has no
     * Coulomb friction: with the brake open no root watches its speed) a reversal leaves dir
     * stale, and a brake closing then pushed along the motion instead of against it. */
    for (i = 0; i < PLANT_AXES; i++) {
        int s = sign_of(pl->y[4 + i]);
        if (pl->mode[i] == MODE_SLIP && s != 0 && s != pl->dir[i]) {
            pl->dir[i] = s;
            pl->need_reinit = 1;
        }
    }
    if (resolve_modes(pl) != 0 || integrate(pl, t_save + dt, &hit) != 0 ||
        !state_finite(pl->y)) {
        /* The robot stops dead at the last good pose (a crash stop: with its speed kept,
         * a robot running out of the model's range, e.g. into the 4th-axis shaft's
         * length stop, would fail again at every call and never get out). */
        memcpy(pl->y, y_save, sizeof y_save);
        memcpy(pl->mode, mode_save, sizeof mode_save);
        memcpy(pl->dir, dir_save, sizeof dir_save);
        pl->failed = 1; /* the call started at rest: its repeat would fail the same way */
        for (i = 0; i < PLANT_AXES; i++) {
            pl->failed &= pl->y[4 + i] == 0.0;
            pl->y[4 + i] = 0.0;
        }
        pl->t = t_save;
        pl->need_reinit = 1;
        return PLANT_SOLVER;
    }
    pl->failed = 0;
    pl->t = t_save + dt; /* exactly, whatever the events */
    pl->stats.steps++;
    if (hit >= 0) {
        if (axis)
            *axis = hit;
        return PLANT_END_STOP;
    }
    return PLANT_OK;
}

void plant_motor_state(const RobotPlant *pl, double theta_m[PLANT_AXES],
                       double omega_m[PLANT_AXES])
{
    int i;
    for (i = 0; i < PLANT_AXES; i++) {
        if (theta_m)
            theta_m[i] = pl->r[i] * pl->y[i];
        if (omega_m)
            omega_m[i] = pl->r[i] * pl->y[4 + i];
    }
}

void plant_arm_state(const RobotPlant *pl, double theta[PLANT_AXES], double dtheta[PLANT_AXES])
{
    int i;
    for (i = 0; i < PLANT_AXES; i++) {
        if (theta)
            theta[i] = pl->y[i];
        if (dtheta)
            dtheta[i] = pl->y[4 + i];
    }
}

void plant_motor_torque(const RobotPlant *pl, double tau_m[PLANT_AXES])
{
    memcpy(tau_m, pl->tau_m, sizeof pl->tau_m);
}

int plant_end_stop_contact(const RobotPlant *pl, int axis)
{
    if (axis < 0 || axis >= PLANT_AXES)
        return 0;
    return pl->mode[axis] == MODE_STOP_LO ? -1 : pl->mode[axis] == MODE_STOP_HI ? 1 : 0;
}

double plant_time(const RobotPlant *pl)
{
    return pl->t;
}

void plant_stats(const RobotPlant *pl, PlantStats *st)
{
    *st = pl->stats;
}

void plant_destroy(RobotPlant *pl)
{
    if (!pl)
        return;
    if (pl->cvode)
        CVodeFree(&pl->cvode);
    if (pl->ark)
        ERKStepFree(&pl->ark);
    if (pl->ark_free)
        ERKStepFree(&pl->ark_free);
    if (pl->table)
        ARKodeButcherTable_Free(pl->table);
    if (pl->NLS)
        SUNNonlinSolFree(pl->NLS);
    if (pl->nv_y)
        N_VDestroy(pl->nv_y);
    if (pl->nv_abstol)
        N_VDestroy(pl->nv_abstol);
    if (pl->ctx)
        SUNContext_Free(&pl->ctx);
    free(pl);
}

static void quiet(int code, const char *module, const char *function, char *msg, void *user)
{
    (void)code, (void)module, (void)function, (void)msg, (void)user;
}

/* Error weights of the ERK instances: 1 for every component. With fixed steps ARKODE reads
 * them only for its "too much accuracy requested" test (a norm per step that decides
 * nothing without step adaptivity); its default for fixed steps, the smallest normal
 * double (SUN_SMALL_REAL), makes every product y_i w_i in that norm subnormal, and each
 * subnormal costs the CPU a microcode assist (measured: 7.6 % of the closed loop's time,
 * perf). The solution does not depend on them: the same bits. */
static int unit_weights(N_Vector y, N_Vector ewt, void *user)
{
    (void)y, (void)user;
    N_VConst(1.0, ewt);
    return 0;
}

/* Kutta's third-order method (Hairer, Norsett, Wanner I, Table 1.1): c = (0, 1/2, 1),
 * three stages, no embedding (fixed steps). */
static ARKodeButcherTable kutta3(void)
{
    static const double c[3] = {0.0, 0.5, 1.0};
    static const double A[9] = {0.0, 0.0, 0.0, 0.5, 0.0, 0.0, -1.0, 2.0, 0.0};
    static const double b[3] = {1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0};
    return ARKodeButcherTable_Create(3, 3, 0, (double *)c, (double *)A, (double *)b, NULL);
}

/* ARKODE allocates its interpolation module at the first step after create: one step of a
 * microsecond here, so that no call of plant_step allocates (cyclic code); the state goes
 * back to t = 0 by the reset every step makes first (step_end). */
static int warm_up(void *ark)
{
    RobotPlant *pl;
    sunrealtype tr;
    N_Vector y;
    if (ERKStepGetUserData(ark, (void **)&pl) != ARK_SUCCESS)
        return -1;
    y = N_VClone(pl->nv_y);
    if (!y)
        return -1;
    N_VScale(1.0, pl->nv_y, y);
    int rc = ERKStepSetFixedStep(ark, 1e-6) == ARK_SUCCESS &&
             ERKStepSetStopTime(ark, 1e-6) == ARK_SUCCESS &&
             ERKStepEvolve(ark, 1e-6, y, &tr, ARK_NORMAL) >= 0 &&
             ERKStepReset(ark, 0.0, pl->nv_y) == ARK_SUCCESS &&
             ERKStepSetFixedStep(ark, pl->h) == ARK_SUCCESS;
    N_VDestroy(y);
    return rc ? 0 : -1;
}

static int setup_erk(RobotPlant *pl, const int dirs[NROOTS])
{
    pl->ark = ERKStepCreate(rhs, 0.0, pl->nv_y, pl->ctx);
    pl->ark_free = ERKStepCreate(rhs, 0.0, pl->nv_y, pl->ctx);
    pl->table = kutta3();
    pl->h = PLANT_ERK_H;
    if (!pl->ark_free || !pl->table || ERKStepSetTable(pl->ark_free, pl->table) != ARK_SUCCESS ||
        ERKStepSetFixedStep(pl->ark_free, pl->h) != ARK_SUCCESS ||
        ERKStepSetUserData(pl->ark_free, pl) != ARK_SUCCESS ||
        ERKStepSetMaxNumSteps(pl->ark_free, PLANT_ERK_MAX_STEPS) != ARK_SUCCESS ||
        ERKStepSetErrHandlerFn(pl->ark_free, quiet, NULL) != ARK_SUCCESS ||
        ERKStepWFtolerances(pl->ark_free, unit_weights) != ARK_SUCCESS)
        return -1;
    if (warm_up(pl->ark_free) != 0)
        return -1;
    if (!pl->ark || ERKStepSetTable(pl->ark, pl->table) != ARK_SUCCESS ||
        ERKStepSetFixedStep(pl->ark, pl->h) != ARK_SUCCESS ||
        ERKStepSetUserData(pl->ark, pl) != ARK_SUCCESS ||
        ERKStepSetMaxNumSteps(pl->ark, PLANT_ERK_MAX_STEPS) != ARK_SUCCESS ||
        ERKStepRootInit(pl->ark, NROOTS, roots) != ARK_SUCCESS ||
        ERKStepSetRootDirection(pl->ark, (int *)dirs) != ARK_SUCCESS ||
        ERKStepSetNoInactiveRootWarn(pl->ark) != ARK_SUCCESS)
        return -1;
    if (ERKStepSetErrHandlerFn(pl->ark, quiet, NULL) != ARK_SUCCESS ||
        ERKStepWFtolerances(pl->ark, unit_weights) != ARK_SUCCESS)
        return -1;
    return warm_up(pl->ark);
}

static int setup_cvode(RobotPlant *pl, int dirs[NROOTS])
{
    double *atol = N_VGetArrayPointer(pl->nv_abstol);
    int i;
    for (i = 0; i < PLANT_AXES; i++) {
        atol[i] = pl->pp.rtol * 0.1;   /* rad */
        atol[4 + i] = pl->pp.rtol * 10.0; /* rad/s */
    }
    pl->cvode = CVodeCreate(CV_ADAMS, pl->ctx);
    if (!pl->cvode || CVodeInit(pl->cvode, rhs, 0.0, pl->nv_y) != CV_SUCCESS ||
        CVodeSVtolerances(pl->cvode, pl->pp.rtol, pl->nv_abstol) != CV_SUCCESS ||
        CVodeSetUserData(pl->cvode, pl) != CV_SUCCESS)
        return -1;
    pl->NLS = SUNNonlinSol_FixedPoint(pl->nv_y, 0, pl->ctx);
    if (!pl->NLS || CVodeSetNonlinearSolver(pl->cvode, pl->NLS) != CV_SUCCESS ||
        CVodeSetMaxNumSteps(pl->cvode, PLANT_MAX_STEPS) != CV_SUCCESS ||
        CVodeSetMaxHnilWarns(pl->cvode, -1) != CV_SUCCESS ||
        CVodeRootInit(pl->cvode, NROOTS, roots) != CV_SUCCESS ||
        CVodeSetRootDirection(pl->cvode, dirs) != CV_SUCCESS ||
        CVodeSetNoInactiveRootWarn(pl->cvode) != CV_SUCCESS)
        return -1;
    /* The plant reports failures by status; CVODE's own messages would go to stderr. */
    return CVodeSetErrHandlerFn(pl->cvode, quiet, NULL) == CV_SUCCESS ? 0 : -1;
}

static int setup_solver(RobotPlant *pl)
{
    int dirs[NROOTS], i;
    if (SUNContext_Create(NULL, &pl->ctx) != 0)
        return -1;
    pl->nv_y = N_VNew_Serial(2 * PLANT_AXES, pl->ctx);
    pl->nv_abstol = N_VNew_Serial(2 * PLANT_AXES, pl->ctx);
    if (!pl->nv_y || !pl->nv_abstol)
        return -1;
    /* Fused vector operations (one loop for a linear combination instead of a chain of
     * N_VScale / N_VLinearSum calls): the integrators clone nv_y, so every vector has them.
     * With 8 components the calls, not the arithmetic, are the cost. */
    if (N_VEnableFusedOps_Serial(pl->nv_y, SUNTRUE) != 0 || plant_vector_ops(pl->nv_y) != 0)
        return -1;
    memcpy(N_VGetArrayPointer(pl->nv_y), pl->y, sizeof pl->y);
    for (i = 0; i < NROOTS; i++)
        dirs[i] = -1; /* every event is a fall through zero */
    return pl->pp.integrator == PLANT_CVODE ? setup_cvode(pl, dirs) : setup_erk(pl, dirs);
}

RobotPlant *plant_create(const PlantParams *pp, const double theta0[PLANT_AXES],
                         ParseError *err)
{
    RobotPlant *pl;
    double acc[PLANT_AXES];
    int none[PLANT_AXES] = {0, 0, 0, 0}, i;
    if (!pp || !theta0) {
        parse_error_set(err, PARSE_ERR_VALUE, NULL, 0, NULL, NULL, "plant: no parameters or pose");
        return NULL;
    }
    if (plant_params_validate(pp, err) != 0)
        return NULL;
    pl = calloc(1, sizeof *pl);
    if (!pl) {
        parse_error_set(err, PARSE_ERR_LIMIT, NULL, 0, NULL, NULL, "plant: out of memory");
        return NULL;
    }
    pl->pp = *pp;
    for (i = 0; i < PLANT_AXES; i++) {
        pl->r[i] = i < 3 ? pp->robot.GearRatio : pp->robot.GearRatioAxis4;
        pl->coulomb[i] = i < 3 ? pp->robot.FrictionCoulomb : 0.0;
        pl->lo[i] = i < 3 ? pp->robot.ThetaMin : -PLANT_THETA4_LIMIT;
        pl->hi[i] = i < 3 ? pp->robot.ThetaMax : PLANT_THETA4_LIMIT;
        pl->dir[i] = 1;
        if (!isfinite(theta0[i]) || theta0[i] < pl->lo[i] || theta0[i] > pl->hi[i]) {
            parse_error_set(err, PARSE_ERR_VALUE, NULL, 0, NULL, NULL,
                            "plant: theta0[%d] = %g outside the end stops [%g, %g] rad", i + 1,
                            theta0[i], pl->lo[i], pl->hi[i]);
            free(pl);
            return NULL;
        }
        pl->y[i] = theta0[i];
        pl->mode[i] = theta0[i] == pl->lo[i] ? MODE_STOP_LO
                      : theta0[i] == pl->hi[i] ? MODE_STOP_HI : MODE_SLIP;
    }
    if (dynamics(pl, pl->y, none, acc, NULL) != 0) {
        parse_error_set(err, PARSE_ERR_VALUE, NULL, 0, NULL, NULL,
                        "plant: theta0 is not a pose of the model (unreachable, singular or "
                        "outside the 4th-axis shaft range)");
        free(pl);
        return NULL;
    }
    if (setup_solver(pl) != 0) {
        parse_error_set(err, PARSE_ERR_LIMIT, NULL, 0, NULL, NULL, "plant: SUNDIALS set-up failed");
        plant_destroy(pl);
        return NULL;
    }
    memset(&pl->stats, 0, sizeof pl->stats); /* the checks and the warm-up are not steps */
    pl->need_reinit = 1;
    return pl;
}
