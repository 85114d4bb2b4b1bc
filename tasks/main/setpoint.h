/* setpoint.h -- the joint set values of one path sample (thesis 5.1, 8.2): inverse
 * kinematics of the plate position, joint velocity and acceleration from the inverse
 * Jacobian; axis 4 held. Bounded work, a status instead of a NaN. */
#ifndef SETPOINT_H
#define SETPOINT_H

#include "robot/kinematics.h"
#include "robot/path.h"
#include "robot/path_workspace.h"

typedef struct JointSet {
    double theta[4];    /* rad, arm side */
    double dtheta[4];   /* rad/s */
    double ddtheta[4];  /* rad/s^2 */
    double cs[3], sn[3];/* cos, sin of theta[0..2] (the IK's own, to rounding) */
} JointSet;

/* The cos and sin of the arm angles at the last two points a line jog's border check took
 * them for (path_ws_arm_cs): it checks the stop from the sample two cycles ahead, whose set
 * value then needs the same (~380 instructions). Keyed by the point's exact bits; cleared
 * with a new parameter set. */
typedef struct ArmCsMemo {
    double p[2][3], c[2][3], s[2][3];
    int valid[2];
    int next;          /* the entry written next */
} ArmCsMemo;

void setpoint_memo_clear(ArmCsMemo *m);
/* path_ws_arm_cs(f, p, c, s, NULL), from the memo when p is in it; a KIN_OK answer is kept
 * (the border check's call; setpoint_from_sample only reads the memo). */
KinStatus setpoint_arm_cs(PathWsFast *f, ArmCsMemo *m, const double p[3], double c[3],
                          double s[3]);

/* The set values of sample s for the parameter set of f (path_ws_fast_init): the arm
 * angles' cos and sin from the workspace check's algebraic IK (path_ws_arm_cs: kin_inverse's
 * angles to ~1e-15 rad, no trig but one atan2 an arm), the rates from them without trig
 * (kin_joint_acceleration_cs). theta4 is kept (the 4th axis holds its angle, rate 0). KIN_OK,
 * OUTSIDE_LIMITS or the kinematics' status, with *js untouched. */
KinStatus setpoint_from_sample(PathWsFast *f, ArmCsMemo *m, const PathSample *s, double theta4,
                               JointSet *js);

/* A set at rest at the angles theta (rates 0). */
void setpoint_at_rest(const double theta[4], JointSet *js);

/* TCP from arm angles (FK); KIN_OK or its status with p untouched. */
KinStatus setpoint_tcp(const RobotParameter *P, const double theta[3], double p[3]);

#endif
