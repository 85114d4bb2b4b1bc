/* kinematics.h -- position, velocity and acceleration kinematics of the Delta robot in
 * the MODEL.md convention (y up, theta positive downward, elbow offset l4r included).
 * Pure functions: no allocation, bounded work, usable from cyclic code. */
#ifndef KINEMATICS_H
#define KINEMATICS_H

#include <math.h>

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

/* cos and sin of arm i's angle i * 2 pi / 3 as libm (glibc 2.36) gives them for that double,
 * as hex literals: the same bits as computing them, without two libm calls a rotation.
 * Inline with the rotations below: Main1 rotates ~25 times a cycle (~30 instructions a call
 * otherwise). Another i is computed. */
static inline void kin_arm_rotation(int i, double *c, double *s)
{
    static const double kc[3] = {0x1p+0, -0x1.0000000000002p-1, -0x1.ffffffffffff9p-2};
    static const double ks[3] = {0x0p+0, 0x1.bb67ae8584ca9p-1, -0x1.bb67ae8584cacp-1};
    if (i >= 0 && i < 3) {
        *c = kc[i];
        *s = ks[i];
    } else {
        double a = i * 2.0943951023931954923;   /* 2 pi / 3 */
        *c = cos(a);
        *s = sin(a);
    }
}

/* Arm i (0..2) sits at alpha_i = i*2pi/3. Base frame <-> arm frame. */
static inline void kin_to_arm(int i, const double v[3], double v_arm[3])
{
    double c, s;
    kin_arm_rotation(i, &c, &s);
    double x = v[0], y = v[1], z = v[2];
    v_arm[0] = x * c - z * s;
    v_arm[1] = y;
    v_arm[2] = x * s + z * c;
}

static inline void kin_from_arm(int i, const double v_arm[3], double v[3])
{
    double c, s;
    kin_arm_rotation(i, &c, &s);
    double x = v_arm[0], y = v_arm[1], z = v_arm[2];
    v[0] = x * c + z * s;
    v[1] = y;
    v[2] = -x * s + z * c;
}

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

/* kin_joint_acceleration at a pose known as the cos c, sin s of its arm angles (and p, the
 * plate centre they close on): the same rates for c = cos theta, s = sin theta, with no
 * inverse kinematics and no trig. Errors: BAD_INPUT, SINGULAR. */
KinStatus kin_joint_acceleration_cs(const RobotParameter *P, const double c[3],
                                    const double s[3], const double p[3], const double v[3],
                                    const double a[3], double dtheta[3], double ddtheta[3],
                                    KinInfo *info);

/* KIN_OK when p lies in the workspace cylinder, else OUTSIDE_WORKSPACE or BAD_INPUT. */
KinStatus kin_workspace_check(const RobotParameter *P, const double p[3]);

#endif
