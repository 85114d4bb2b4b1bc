/* setpoint.h -- the joint set values of one path sample (thesis 5.1, 8.2): inverse
 * kinematics of the plate position, joint velocity and acceleration from the inverse
 * Jacobian; axis 4 held. Bounded work, a status instead of a NaN. */
#ifndef SETPOINT_H
#define SETPOINT_H

#include "robot/kinematics.h"
#include "robot/path.h"

typedef struct JointSet {
    double theta[4];    /* rad, arm side */
    double dtheta[4];   /* rad/s */
    double ddtheta[4];  /* rad/s^2 */
} JointSet;

/* theta4 is kept (the 4th axis holds its angle, rate 0). KIN_OK or the kinematics' status
 * with *js untouched. */
KinStatus setpoint_from_sample(const RobotParameter *P, const PathSample *s, double theta4,
                               JointSet *js);

/* TCP from arm angles (FK); KIN_OK or its status with p untouched. */
KinStatus setpoint_tcp(const RobotParameter *P, const double theta[3], double p[3]);

#endif
