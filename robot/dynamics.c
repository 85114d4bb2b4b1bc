/* dynamics.c -- the exact model: closed-form inverse dynamics (one generated kernel,
 * delta_exact_inverse, or delta_exact_inverse_at from a known plate state, plus statuses
 * and friction) and the reduced mass matrix in theta
 * on the 7-coordinate kernels of generated/delta_model.h. In both the constraint forces are
 * eliminated through the plate rows of Lagrange's equations (one 3x3 inverse). Also the
 * one place where arm-side torques become motor torques (dyn_motor_torques). */
#include <math.h>
#include <stddef.h>
#include "generated/delta_model.h"
#include "robot/dynamics.h"
#include "robot/finite.h"
#include "robot/kinematics.h"

/* The singularity measure is the generated one (generated/delta_status.h): sigma, the
 * Hadamard ratio det Phi_p / prod |rows| of dPhi/dp, refused at or below
 * DELTA_SINGULAR_EPS (why that value: there). */

const char *dyn_status_str(DynStatus s)
{
    switch (s) {
    case DYN_OK: return "ok";
    case DYN_BAD_INPUT: return "non-finite input";
    case DYN_BAD_PARAM: return "parameter set outside the model's valid range";
    case DYN_UNREACHABLE: return "forward kinematics unreachable";
    case DYN_SHAFT_RANGE: return "4th-axis shaft length out of range";
    case DYN_SINGULAR: return "singular constraint Jacobian";
    case DYN_OVERFLOW: return "result not finite";
    }
    return "unknown status";
}

double dyn_friction(const RobotParameter *P, double omega)
{
    double w = fabs(omega), t;
    const double w1 = P->FrictionSpeed1, w2 = P->FrictionSpeed2, w3 = P->FrictionSpeed3;
    if (omega == 0.0)
        return 0.0;
    if (w <= w1)
        t = P->FrictionTorque1 * w / w1;
    else if (w <= w2)
        t = P->FrictionTorque1 + (P->FrictionTorque2 - P->FrictionTorque1) * (w - w1) / (w2 - w1);
    else if (w <= w3)
        t = P->FrictionTorque2 + (P->FrictionTorque3 - P->FrictionTorque2) * (w - w2) / (w3 - w2);
    else
        t = P->FrictionTorque3;
    t += P->FrictionCoulomb;
    return omega > 0.0 ? t : -t;
}

int dyn_params_in_range(const RobotParameter *P)
{
    return isfinite(P->l3) && P->l3 > 0.0 && isfinite(P->GearRatio) && P->GearRatio > 0.0 &&
           isfinite(P->GearRatioAxis4) && P->GearRatioAxis4 > 0.0 && P->Middle11 > 0.0 &&
           P->Middle12 > 0.0 && isfinite(P->Middle11 + P->Middle12);
}

int dyn_params_finite(const RobotParameter *P)
{
    int i;
    for (i = 0; i < robot_param_field_count; i++)
        if (!isfinite(robot_param_get(P, &robot_param_fields[i])))
            return 0;
    return 1;
}

int dyn_shaft_in_range(const RobotParameter *P, const double p[3])
{
    double dy = p[1] + P->Middle2 - P->Middleheight;
    double l2 = p[0] * p[0] + dy * dy + p[2] * p[2];
    double lo = P->Middle11 > P->Middle12 ? P->Middle11 : P->Middle12;
    double hi = P->Middle11 + P->Middle12;
    return l2 >= lo * lo && l2 <= hi * hi;
}

void dyn_motor_torques(const RobotParameter *P, const double tau_arm[4], double tau[4])
{
    int i;
    for (i = 0; i < 4; i++)
        tau[i] = tau_arm[i] / (i < 3 ? P->GearRatio : P->GearRatioAxis4);
}

static double row_norm(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

/* inv = A^-1 by the adjugate; 0 when A is singular: |det A| / prod |rows| (the generated
 * kernels' sigma) at or below DELTA_SINGULAR_EPS. */
static int invert3(const double A[9], double inv[9])
{
    double c0 = A[4] * A[8] - A[5] * A[7];
    double c1 = A[5] * A[6] - A[3] * A[8];
    double c2 = A[3] * A[7] - A[4] * A[6];
    double det = A[0] * c0 + A[1] * c1 + A[2] * c2, r;
    if (!(fabs(det) > DELTA_SINGULAR_EPS * row_norm(A) * row_norm(A + 3) * row_norm(A + 6)))
        return 0;
    r = 1.0 / det;
    inv[0] = c0 * r;
    inv[1] = (A[2] * A[7] - A[1] * A[8]) * r;
    inv[2] = (A[1] * A[5] - A[2] * A[4]) * r;
    inv[3] = c1 * r;
    inv[4] = (A[0] * A[8] - A[2] * A[6]) * r;
    inv[5] = (A[2] * A[3] - A[0] * A[5]) * r;
    inv[6] = c2 * r;
    inv[7] = (A[1] * A[6] - A[0] * A[7]) * r;
    inv[8] = (A[0] * A[4] - A[1] * A[3]) * r;
    return 1;
}

/* y = -A^-1 (d o x + g) with d the diagonal of the theta block (g may be NULL). */
static void plate_rates(const DynLift *L, const double x[3], const double g[3], double y[3])
{
    double v[3];
    int i;
    for (i = 0; i < 3; i++)
        v[i] = L->phi_theta[i] * x[i] + (g ? g[i] : 0.0);
    for (i = 0; i < 3; i++)
        y[i] = -(L->phi_p_inv[3 * i] * v[0] + L->phi_p_inv[3 * i + 1] * v[1] +
                 L->phi_p_inv[3 * i + 2] * v[2]);
}

/* Constraint Jacobian blocks and the inverse of dPhi/dp at a plate position p. */
static DynStatus lift_position(const RobotParameter *P, const double theta[4],
                               const double p[3], DynLift *L)
{
    double phi[3], phi_q[21];
    int i;
    if (!dyn_shaft_in_range(P, p))
        return DYN_SHAFT_RANGE;
    for (i = 0; i < 4; i++)
        L->q[i] = theta[i];
    for (i = 0; i < 3; i++)
        L->q[4 + i] = p[i];
    delta_constraint(P, L->q, phi, phi_q);
    for (i = 0; i < 3; i++) {
        L->phi_theta[i] = phi_q[7 * i + i];
        L->phi_p[3 * i] = phi_q[7 * i + 4];
        L->phi_p[3 * i + 1] = phi_q[7 * i + 5];
        L->phi_p[3 * i + 2] = phi_q[7 * i + 6];
    }
    if (!invert3(L->phi_p, L->phi_p_inv))
        return DYN_SINGULAR;
    return DYN_OK;
}

static DynStatus lift_rates(const RobotParameter *P, const double dtheta[4],
                            const double ddtheta[4], DynLift *L)
{
    int i;
    for (i = 0; i < 4; i++)
        L->qd[i] = dtheta[i];
    plate_rates(L, dtheta, NULL, L->qd + 4);
    if (ddtheta) {
        double gamma[3];
        delta_constraint_bias(P, L->q, L->qd, gamma);
        for (i = 0; i < 4; i++)
            L->qdd[i] = ddtheta[i];
        plate_rates(L, ddtheta, gamma, L->qdd + 4);
    }
    return DYN_OK;
}

static int inputs_finite(const double dtheta[4], const double ddtheta[4])
{
    return robot_all_finite(dtheta, 4) && (ddtheta == NULL || robot_all_finite(ddtheta, 4));
}

DynStatus dyn_lift_at(const RobotParameter *P, const double theta[4], const double p[3],
                      const double dtheta[4], const double ddtheta[4], DynLift *L)
{
    DynStatus st;
    if (!robot_all_finite(theta, 4) || !robot_all_finite(p, 3) || !inputs_finite(dtheta, ddtheta))
        return DYN_BAD_INPUT;
    if (!dyn_params_in_range(P))
        return DYN_BAD_PARAM;
    if ((st = lift_position(P, theta, p, L)) != DYN_OK)
        return st;
    return lift_rates(P, dtheta, ddtheta, L);
}

DynStatus dyn_lift(const RobotParameter *P, const double theta[4], const double dtheta[4],
                   const double ddtheta[4], DynLift *L)
{
    double p[3];
    KinStatus ks;
    DynStatus st;
    if (!robot_all_finite(theta, 4) || !inputs_finite(dtheta, ddtheta))
        return DYN_BAD_INPUT;
    if (!dyn_params_in_range(P))
        return DYN_BAD_PARAM;
    ks = kin_forward(P, theta, p, NULL);
    if (ks == KIN_UNREACHABLE)
        return DYN_UNREACHABLE;
    if (ks != KIN_OK)
        return DYN_SINGULAR;
    if ((st = lift_position(P, theta, p, L)) != DYN_OK)
        return st;
    return lift_rates(P, dtheta, ddtheta, L);
}

/* Non-finite output from finite inputs: blame the parameters if any is not finite. */
static DynStatus overflow_status(const RobotParameter *P)
{
    return dyn_params_finite(P) ? DYN_OVERFLOW : DYN_BAD_PARAM;
}

/* The status of an exact kernel (forward kinematics as kin_forward): the generated one,
 * with the 4th-axis shaft range on its plate centre p checked between UNREACHABLE and
 * SINGULAR (the kernel returns the first failing check in that order). A NaN check
 * quantity (DYN_OVERFLOW here) may be a non-finite parameter: the caller passes the status
 * through failed(). */
static DynStatus exact_status(const RobotParameter *P, DeltaStatus st, const double p[3])
{
    switch (st) {
    case DELTA_NOT_FINITE: return DYN_OVERFLOW;
    case DELTA_DEGENERATE: return DYN_SINGULAR;
    case DELTA_UNREACHABLE: return DYN_UNREACHABLE;
    default: break;
    }
    if (!dyn_shaft_in_range(P, p))
        return DYN_SHAFT_RANGE;
    return st == DELTA_OK ? DYN_OK : DYN_SINGULAR;
}

/* The status a failed call returns: an overflow from finite inputs is blamed on the
 * parameter set when a field of it is not finite. Outside exact_status, so the set is
 * walked only on that path (inlined there, it costs ~20 instructions a call). */
static DynStatus failed(const RobotParameter *P, DynStatus st)
{
    return st == DYN_OVERFLOW ? overflow_status(P) : st;
}

/* Motor torques from arm-side ones, friction of axes 1-3 at dtheta added when asked. */
static void motor_side(const RobotParameter *P, const double tau_arm[4], const double dtheta[4],
                       int friction, double tau[4])
{
    int i;
    dyn_motor_torques(P, tau_arm, tau);
    if (friction)
        for (i = 0; i < 3; i++)
            tau[i] += dyn_friction(P, P->GearRatio * dtheta[i]);
}

DynStatus dyn_inverse_dynamics_ex(const RobotParameter *P, const double theta[4],
                                  const double dtheta[4], const double ddtheta[4],
                                  int friction, DynInverse *out)
{
    /* Computed into a local and copied out only on success: a failed call leaves *out as
     * it was, so no half-written or NaN torque reaches the caller. */
    DynInverse r;
    double p[3], pd[3], pdd[3];
    DynStatus st;
    int i;
    if (!robot_all_finite(theta, 4) || !robot_all_finite(dtheta, 4) || !robot_all_finite(ddtheta, 4))
        return DYN_BAD_INPUT;
    if (!dyn_params_in_range(P))
        return DYN_BAD_PARAM;
    st = exact_status(P, delta_exact_inverse(P, theta, dtheta, ddtheta, r.tau_arm, r.lambda, p,
                                             pd, pdd), p);
    if (st != DYN_OK)
        return failed(P, st);
    motor_side(P, r.tau_arm, dtheta, friction, r.tau);
    if (!robot_all_finite(r.tau, 4) || !robot_all_finite(r.tau_arm, 4) ||
        !robot_all_finite(r.lambda, 3))
        return overflow_status(P);
    for (i = 0; i < 4; i++) {
        r.q[i] = theta[i];
        r.qd[i] = dtheta[i];
        r.qdd[i] = ddtheta[i];
    }
    for (i = 0; i < 3; i++) {
        r.q[4 + i] = p[i];
        r.qd[4 + i] = pd[i];
        r.qdd[4 + i] = pdd[i];
    }
    *out = r;
    return DYN_OK;
}

DynStatus dyn_inverse_dynamics_at(const RobotParameter *P, const double c[4], const double s[4],
                                  const double dtheta[4], const double ddtheta[4],
                                  const double p[3], const double pd[3], const double pdd[3],
                                  int friction, double tau[4])
{
    double tau_arm[4], lambda[3], t[4];
    DynStatus st;
    int i;
    if (!robot_all_finite(c, 4) || !robot_all_finite(s, 4) || !robot_all_finite(dtheta, 4) ||
        !robot_all_finite(ddtheta, 4) || !robot_all_finite(p, 3) || !robot_all_finite(pd, 3) ||
        !robot_all_finite(pdd, 3))
        return DYN_BAD_INPUT;
    if (!dyn_params_in_range(P))
        return DYN_BAD_PARAM;
    st = exact_status(P, delta_exact_inverse_at(P, c, s, dtheta, ddtheta, p, pd, pdd, tau_arm,
                                                lambda), p);
    if (st != DYN_OK)
        return failed(P, st);
    motor_side(P, tau_arm, dtheta, friction, t);
    if (!robot_all_finite(t, 4))
        return overflow_status(P);
    for (i = 0; i < 4; i++)
        tau[i] = t[i];
    return DYN_OK;
}

DynStatus dyn_inverse_dynamics(const RobotParameter *P, const double theta[4],
                               const double dtheta[4], const double ddtheta[4], int friction,
                               double tau[4])
{
    DynInverse out;
    DynStatus st = dyn_inverse_dynamics_ex(P, theta, dtheta, ddtheta, friction, &out);
    int i;
    if (st != DYN_OK)
        return st;
    for (i = 0; i < 4; i++)
        tau[i] = out.tau[i];
    return DYN_OK;
}

/* One generated call: M_theta = T^T M T, b = T^T (M qdd0 + h), T = dq/dtheta = [I4; dp/dtheta],
 * qdd0 the acceleration of q at ddtheta = 0 (delta_theta_model). */
DynStatus dyn_theta_model(const RobotParameter *P, const double theta[4],
                          const double dtheta[4], double M_theta[16], double b[4])
{
    double M[16], bb[4], p[3];
    DynStatus st;
    int i;
    if (!robot_all_finite(theta, 4) || !robot_all_finite(dtheta, 4))
        return DYN_BAD_INPUT;
    if (!dyn_params_in_range(P))
        return DYN_BAD_PARAM;
    st = exact_status(P, delta_theta_model(P, theta, dtheta, M, bb, p), p);
    if (st != DYN_OK)
        return failed(P, st);
    if (!robot_all_finite(M, 16) || !robot_all_finite(bb, 4))
        return overflow_status(P);
    for (i = 0; i < 16; i++)
        M_theta[i] = M[i];
    for (i = 0; i < 4; i++)
        b[i] = bb[i];
    return DYN_OK;
}
