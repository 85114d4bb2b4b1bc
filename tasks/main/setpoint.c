/* setpoint.c -- joint set values from a path sample (setpoint.h). */
#include "tasks/main/setpoint.h"

#include <math.h>

KinStatus setpoint_from_sample(const RobotParameter *P, const PathSample *s, double theta4,
                               JointSet *js)
{
    double th[3], dth[3], ddth[3];
    KinInfo info;
    KinStatus st = kin_joint_acceleration(P, s->p, s->v, s->a, th, dth, ddth, &info);
    if (st != KIN_OK)
        return st;
    for (int i = 0; i < 3; i++)
        if (th[i] < P->ThetaMin || th[i] > P->ThetaMax)
            return KIN_OUTSIDE_LIMITS;
    for (int i = 0; i < 3; i++) {
        js->theta[i] = th[i];
        js->dtheta[i] = dth[i];
        js->ddtheta[i] = ddth[i];
    }
    js->theta[3] = theta4;
    js->dtheta[3] = 0.0;
    js->ddtheta[3] = 0.0;
    return KIN_OK;
}

KinStatus setpoint_tcp(const RobotParameter *P, const double theta[3], double p[3])
{
    KinInfo info;
    return kin_forward(P, theta, p, &info);
}
