/* dynamics.h -- the exact model (thesis future work 12.3): closed-form inverse dynamics of
 * the Delta robot from theta, dtheta, ddtheta with no integration, and the 4x4 mass matrix
 * and bias in theta for the plant simulation. Hand-written glue over generated/delta_model.h.
 * Pure functions: no allocation, bounded work, a status instead of a NaN. */
#ifndef DYNAMICS_H
#define DYNAMICS_H

#include "robot/robot_param.h"

typedef enum DynStatus {
    DYN_OK = 0,
    DYN_BAD_INPUT,     /* a non-finite theta, dtheta or ddtheta */
    DYN_BAD_PARAM,     /* parameter set outside the model's range (l3, gear ratio <= 0, NaN) */
    DYN_UNREACHABLE,   /* forward kinematics has no solution for these arm angles */
    DYN_SHAFT_RANGE,   /* |D - A| outside [max(Middle11, Middle12), Middle11 + Middle12] */
    DYN_SINGULAR,      /* the constraint Jacobian dPhi/dp is singular here */
    DYN_OVERFLOW       /* finite inputs, but a result overflowed */
} DynStatus;

/* The redundant state q = (th1..th4, x, y, z) of generated/delta_model.h that belongs to
 * (theta, dtheta, ddtheta): p by closed-form forward kinematics, its rates exactly from the
 * velocity and acceleration constraints Phi_q qd = 0, Phi_q qdd + gamma = 0. */
typedef struct DynLift {
    double q[7], qd[7], qdd[7];
    double phi_theta[3];   /* dPhi_i/dth_i (the theta block of Phi_q is diagonal) */
    double phi_p[9];       /* dPhi/dp, row-major 3x3 */
    double phi_p_inv[9];   /* its inverse */
} DynLift;

/* Result of the inverse dynamics with its by-products. Lagrange's equations read
 * M(q) qdd + h(q, qd) = (tau_arm, 0, 0, 0) + Phi_q^T lambda. */
typedef struct DynInverse {
    double tau[4];       /* motor torques [N m], MODEL.md sign: positive drives theta positive */
    double tau_arm[4];   /* arm-side torques r_i * (tau_i - tau_f,i) [N m] */
    double lambda[3];    /* constraint multipliers [N/m]: generalised force Phi_q^T lambda */
    double q[7], qd[7], qdd[7]; /* the lifted state (as DynLift) */
} DynInverse;

const char *dyn_status_str(DynStatus s);

/* Motor torques from arm-side ones, tau_m,i = tau_arm,i / r_i (r = GearRatio, axis 4
 * GearRatioAxis4): the one place of the conversion. Every generated kernel is arm side
 * (the generalised forces Q of Lagrange's equations); the rotor inertias are already in
 * the model's mass matrix on the arm side, so nothing else changes sides. */
void dyn_motor_torques(const RobotParameter *P, const double tau_arm[4], double tau[4]);

/* Friction torque of axes 1-3 at motor speed omega [rad/s] (MODEL.md, thesis 4.4). */
double dyn_friction(const RobotParameter *P, double omega);

/* 1 when the parameters the generated kernels divide by or take roots of (l3, the gear
 * ratios, Middle11, Middle12) are finite and > 0; the dynamic models check the same. */
int dyn_params_in_range(const RobotParameter *P);

/* 1 when every field of the parameter set is finite. Not part of the per-call checks (it
 * walks the whole set): the models run it when a result came out non-finite or singular,
 * to blame a NaN or infinite parameter rather than the motion. */
int dyn_params_finite(const RobotParameter *P);

/* 1 while the 4th-axis shaft is defined at plate centre p:
 * max(Middle11, Middle12) <= |D - A| <= Middle11 + Middle12 (MODEL.md body 6). */
int dyn_shaft_in_range(const RobotParameter *P, const double p[3]);

/* q, qd, qdd from theta, dtheta, ddtheta (ddtheta may be NULL: qdd then not filled). */
DynStatus dyn_lift(const RobotParameter *P, const double theta[4], const double dtheta[4],
                   const double ddtheta[4], DynLift *lift);

/* The same at a given plate position p (no forward kinematics): for models that carry p
 * as a state. p must satisfy the closure; the rates then follow exactly. */
DynStatus dyn_lift_at(const RobotParameter *P, const double theta[4], const double p[3],
                      const double dtheta[4], const double ddtheta[4], DynLift *lift);

/* Motor torques of the four axes, friction of axes 1-3 added when friction != 0. */
DynStatus dyn_inverse_dynamics(const RobotParameter *P, const double theta[4],
                               const double dtheta[4], const double ddtheta[4], int friction,
                               double tau[4]);

/* The same with reaction forces, arm-side torques and the lifted state. On any status but
 * DYN_OK *out is left as it was (as tau is by dyn_inverse_dynamics). */
DynStatus dyn_inverse_dynamics_ex(const RobotParameter *P, const double theta[4],
                                  const double dtheta[4], const double ddtheta[4],
                                  int friction, DynInverse *out);

/* dyn_inverse_dynamics from a known plate state, for a caller that has it already (Main1:
 * p, v, a of a path sample, the angles by inverse kinematics with their cos and sin): one
 * generated call, delta_exact_inverse_at, with no trig, no forward kinematics and no
 * plate-rate solve (~30 % fewer instructions, tests/bench). c[i] = cos theta_i,
 * s[i] = sin theta_i (axes 1-4); dtheta, ddtheta the axis rates [rad/s, rad/s^2]; p, pd, pdd
 * the plate centre [m] and its velocity [m/s] and acceleration [m/s^2]. The caller
 * guarantees they belong together to rounding (p on the closure of theta, pd = J dtheta,
 * pdd its derivative): nothing here checks that, and an inconsistent state gives the
 * torques of no motion. Statuses as dyn_inverse_dynamics, less DYN_UNREACHABLE (there is
 * no forward kinematics to fail): DYN_BAD_INPUT (any input not finite), DYN_BAD_PARAM,
 * DYN_SHAFT_RANGE (on p), DYN_SINGULAR (sigma of dPhi/dp at p), DYN_OVERFLOW; tau written
 * only on DYN_OK. */
DynStatus dyn_inverse_dynamics_at(const RobotParameter *P, const double c[4], const double s[4],
                                  const double dtheta[4], const double ddtheta[4],
                                  const double p[3], const double pd[3], const double pdd[3],
                                  int friction, double tau[4]);

/* Reduced model in theta (arm side): M_theta(theta) ddtheta + b(theta, dtheta) = tau_arm,
 * tau_arm_i = r_i * tau_motor_i (friction excluded). M_theta row-major 4x4, symmetric. */
DynStatus dyn_theta_model(const RobotParameter *P, const double theta[4],
                          const double dtheta[4], double M_theta[16], double b[4]);

#endif
