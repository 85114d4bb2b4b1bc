/* setpoint.c -- joint set values from a path sample (setpoint.h). */
#include "tasks/main/setpoint.h"

#include <math.h>
#include <string.h>

void setpoint_memo_clear(ArmCsMemo *m)
{
    memset(m, 0, sizeof *m);
}

static int memo_find(const ArmCsMemo *m, const double p[3], double c[3], double s[3])
{
    for (int k = 0; k < 2; k++)
        if (m->valid[k] && memcmp(m->p[k], p, sizeof m->p[k]) == 0) {
            memcpy(c, m->c[k], sizeof m->c[k]);
            memcpy(s, m->s[k], sizeof m->s[k]);
            return 1;
        }
    return 0;
}

KinStatus setpoint_arm_cs(PathWsFast *f, ArmCsMemo *m, const double p[3], double c[3],
                          double s[3])
{
    if (memo_find(m, p, c, s))
        return KIN_OK;
    KinStatus st = path_ws_arm_cs(f, p, c, s, NULL);
    if (st == KIN_OK) {
        int k = m->next;
        memcpy(m->p[k], p, sizeof m->p[k]);
        memcpy(m->c[k], c, sizeof m->c[k]);
        memcpy(m->s[k], s, sizeof m->s[k]);
        m->valid[k] = 1;
        m->next = 1 - k;
    }
    return st;
}

KinStatus setpoint_from_sample(PathWsFast *f, ArmCsMemo *m, const PathSample *s, double theta4,
                               JointSet *js)
{
    const RobotParameter *P = f->P;
    double c[3], sn[3], th[3], dth[3], ddth[3];
    KinInfo info;
    /* the memo is only read here: the entries are the border check's, for the next two */
    KinStatus st = memo_find(m, s->p, c, sn) ? KIN_OK : path_ws_arm_cs(f, s->p, c, sn, NULL);
    if (st != KIN_OK)
        return st;
    for (int i = 0; i < 3; i++) {
        th[i] = atan2(sn[i], c[i]);   /* in (-pi, pi], as kin_inverse's */
        if (th[i] < P->ThetaMin || th[i] > P->ThetaMax)
            return KIN_OUTSIDE_LIMITS;
    }
    st = kin_joint_acceleration_cs(P, c, sn, s->p, s->v, s->a, dth, ddth, &info);
    if (st != KIN_OK)
        return st;
    for (int i = 0; i < 3; i++) {
        js->theta[i] = th[i];
        js->dtheta[i] = dth[i];
        js->ddtheta[i] = ddth[i];
        js->cs[i] = c[i];
        js->sn[i] = sn[i];
    }
    js->theta[3] = theta4;
    js->dtheta[3] = 0.0;
    js->ddtheta[3] = 0.0;
    return KIN_OK;
}

void setpoint_at_rest(const double theta[4], JointSet *js)
{
    memset(js, 0, sizeof *js);
    for (int i = 0; i < 4; i++)
        js->theta[i] = theta[i];
    for (int i = 0; i < 3; i++) {
        js->cs[i] = cos(theta[i]);
        js->sn[i] = sin(theta[i]);
    }
}

KinStatus setpoint_tcp(const RobotParameter *P, const double theta[3], double p[3])
{
    KinInfo info;
    return kin_forward(P, theta, p, &info);
}
