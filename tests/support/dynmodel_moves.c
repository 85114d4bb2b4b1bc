/* dynmodel_moves.c -- joint-space samples of the thesis reference moves (see the header):
 * path sample -> kin_joint_acceleration for θ1..3, a quintic of its own for θ4. Home is
 * the plate centre at θ = 0 from the kinematics of the set in use, not MODEL.md's rounded
 * (0, -0.6545, 0), so "rest at home" rests at θ = 0 exactly and every move starts there. */
#include <math.h>
#include <string.h>
#include "tests/support/dynmodel_moves.h"
#include "tests/support/reference.h"
#include "robot/kinematics.h"

const char *dynmodel_move_name(DynMoveId id)
{
    switch (id) {
    case DYN_MOVE_REST: return "rest at home";
    case DYN_MOVE_PTP80: return "PTP to (-0.1,-0.75,0.3) at 80 m/s^2";
    case DYN_MOVE_PTP100: return "PTP to (-0.1,-0.75,0.3) at 100 m/s^2";
    case DYN_MOVE_PTP160: return "PTP to (0.3,-0.8,0) at 160 m/s^2";
    case DYN_MOVE_CIRCLE: return "circle r=0.2 at 16 rad/s";
    case DYN_MOVE_COUNT: break;
    }
    return "unknown move";
}

static int init_ptp(DynMove *m, const double home[3], const double target[3], double acc)
{
    m->seg.kind = PATH_KIND_PTP;
    if (path_ptp_init(&m->seg.u.ptp, home, target, acc) != PATH_OK)
        return -1;
    m->t_move = m->seg.u.ptp.tf;
    m->t4 = m->t_move;
    return 0;
}

int dynmodel_move_init(DynMove *m, DynMoveId id, const RobotParameter *P, double t_end)
{
    double home[3], span = 0.5;
    int rc = 0;

    if (!P || ref_home(P, home) != 0)
        return -1;
    memset(m, 0, sizeof(*m));
    m->id = id;
    m->P = P;
    switch (id) {
    case DYN_MOVE_REST:
        rc = init_ptp(m, home, home, 1.0); /* zero length: rests at home */
        m->t4 = 0.0;
        break;
    case DYN_MOVE_PTP80: rc = init_ptp(m, home, ref_target1, REF_ACC1_MPS2); break;
    case DYN_MOVE_PTP100: rc = init_ptp(m, home, ref_target1, REF_ACC1_FAST_MPS2); break;
    case DYN_MOVE_PTP160: rc = init_ptp(m, home, ref_target2, REF_ACC2_MPS2); break;
    case DYN_MOVE_CIRCLE:
        m->seg.kind = PATH_KIND_CIRCLE_JOG;
        if (path_circle_jog_init(&m->seg.u.circle, ref_circle_centre, REF_CIRCLE_RADIUS_M,
                                 0.0, 0.0, REF_CIRCLE_SPEED_RADPS, REF_CIRCLE_ACC_RADPS2,
                                 PATH_PROFILE_CUBIC) != PATH_OK)
            return -1;
        m->t_move = m->seg.u.circle.vc.tf;
        m->t4 = DYN_MOVE_CIRCLE_T4;
        break;
    default: return -1;
    }
    if (rc)
        return -1;
    if (id >= DYN_MOVE_PTP80 && id <= DYN_MOVE_PTP160)
        span = m->t_move + 0.05;
    m->t_end = t_end > 0.0 ? t_end : span;
    return 0;
}

/* Quintic 0 -> DYN_MOVE_THETA4 over T, rest before and after. */
static void theta4_profile(double T, double t, double *th, double *dth, double *ddth)
{
    double s, A = DYN_MOVE_THETA4;
    *th = *dth = *ddth = 0.0;
    if (!(T > 0.0))
        return;
    if (t >= T) {
        *th = A;
        return;
    }
    s = t / T;
    *th = A * s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    *dth = A / T * 30.0 * s * s * (1.0 - s) * (1.0 - s);
    *ddth = A / (T * T) * 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s);
}

int dynmodel_move_joint(void *ctx, double t, double theta[4], double dtheta[4],
                   double ddtheta[4])
{
    const DynMove *m = ctx;
    PathSample s;

    if (!(t >= 0.0) || t > m->t_end + 1.0)
        return -1;
    if (path_eval(&m->seg, t, &s) != PATH_OK)
        return -1;
    if (kin_joint_acceleration(m->P, s.p, s.v, s.a, theta, dtheta, ddtheta, NULL) != KIN_OK)
        return -1;
    theta4_profile(m->t4, t, &theta[3], &dtheta[3], &ddtheta[3]);
    return 0;
}
