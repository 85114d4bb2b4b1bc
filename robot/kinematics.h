/* kinematics.h -- position, velocity and acceleration kinematics of the Delta robot in
 * the MODEL.md convention (y up, theta positive downward, elbow offset l4r included).
 * Pure functions: no allocation, bounded work, usable from cyclic code. */
#ifndef KINEMATICS_H
#define KINEMATICS_H

#include "robot/robot_param.h"

typedef enum KinStatus {
    KIN_OK = 0,
    KIN_BAD_INPUT,         /* a non-finite input value, or a finite one so large that a
                              result would overflow */
    KIN_UNREACHABLE,       /* the closure |B - E| = l3 has no solution */
    KIN_SINGULAR,          /* the velocity relation is singular here */
    KIN_OUTSIDE_LIMITS,    /* an arm angle lies outside [ThetaMin, ThetaMax] */
    KIN_OUTSIDE_WORKSPACE  /* the point lies outside the workspace cylinder */
} KinStatus;

/* Which arm (1..3) caused a failure, 0 when none or not arm-specific. */
typedef struct KinInfo {
    int arm;
} KinInfo;

typedef struct KinPassive {
    double beta1;  /* rad, lateral forearm tilt, asin(d_x'/l3) */
    double psi;    /* rad, forearm elevation below horizontal in the arm plane */
    double beta2;  /* rad, relative joint angle psi - theta */
} KinPassive;

const char *kin_status_str(KinStatus s);

/* Arm i (0..2) sits at alpha_i = i*2pi/3. Base frame <-> arm frame. */
void kin_to_arm(int i, const double v[3], double v_arm[3]);
void kin_from_arm(int i, const double v_arm[3], double v[3]);

/* Elbow E of arm i in arm coordinates for upper-arm angle theta. */
void kin_elbow(const RobotParameter *P, double theta, double E[3]);

/* Plate centre p from arm angles theta[0..2]. Errors: BAD_INPUT, UNREACHABLE, SINGULAR. */
KinStatus kin_forward(const RobotParameter *P, const double theta[3], double p[3],
                      KinInfo *info);

/* kin_forward from cos and sin of the arm angles (c[i]^2 + s[i]^2 = 1; the same result for
 * c = cos theta, s = sin theta): for a caller that has them without the angles. */
KinStatus kin_forward_cs(const RobotParameter *P, const double c[3], const double s[3],
                         double p[3], KinInfo *info);

/* Arm angles from plate centre p (radially-outward elbow root), no limit check.
 * Errors: BAD_INPUT, UNREACHABLE (info->arm names the arm; also a point so far away that
 * the closure's squares overflow). */
KinStatus kin_inverse_raw(const RobotParameter *P, const double p[3], double theta[3],
                          KinInfo *info);

/* As kin_inverse_raw, then checks each angle against [ThetaMin, ThetaMax]. */
KinStatus kin_inverse(const RobotParameter *P, const double p[3], double theta[3],
                      KinInfo *info);

/* Passive forearm angles of each arm for a consistent (theta, p). Errors: BAD_INPUT,
 * UNREACHABLE when the pair does not close |B - E| = l3 (relative misfit > 1e-6), with
 * passive[] untouched. */
KinStatus kin_passive(const RobotParameter *P, const double theta[3], const double p[3],
                      KinPassive passive[3]);

/* Joint velocities from plate velocity (inverse Jacobian), theta from kin_inverse_raw.
 * Errors: those of kin_inverse_raw, SINGULAR, BAD_INPUT (also for a rate that overflows). */
KinStatus kin_joint_velocity(const RobotParameter *P, const double p[3], const double v[3],
                             double theta[3], double dtheta[3], KinInfo *info);

/* Joint velocities and accelerations from plate velocity and acceleration. */
KinStatus kin_joint_acceleration(const RobotParameter *P, const double p[3],
                                 const double v[3], const double a[3], double theta[3],
                                 double dtheta[3], double ddtheta[3], KinInfo *info);

/* KIN_OK when p lies in the workspace cylinder, else OUTSIDE_WORKSPACE or BAD_INPUT. */
KinStatus kin_workspace_check(const RobotParameter *P, const double p[3]);

#endif
