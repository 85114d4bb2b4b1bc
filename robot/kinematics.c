/* kinematics.c -- closed-form forward/inverse kinematics, passive forearm angles and the
 * velocity/acceleration kinematics of the Delta robot, in the MODEL.md convention.
 * Each arm is treated in its own frame, where the elbow moves on a circle about the
 * shoulder; the elbow offset l4r just rotates that circle by phi = atan2(l4r, l4). */
#include <math.h>
#include <stddef.h>
#include "robot/finite.h"
#include "robot/kinematics.h"

#define KIN_PI 3.14159265358979323846
/* Singular when the velocity relation's denominator s.E' falls below this fraction of
 * l3*l4: the joint speed for a unit plate speed would exceed ~1e6 times its nominal
 * value, far beyond any motor, so the pose is unusable long before it is exactly singular. */
#define KIN_SINGULAR_EPS 1e-6
/* Virtual elbows closer than this (m) to coincident or collinear leave the sphere
 * intersection undefined. */
#define KIN_COLLINEAR_EPS 1e-9
/* A (theta, p) pair handed to kin_passive closes |B - E| = l3 to rounding (~1e-15
 * relative) when it comes from kin_forward or kin_inverse; beyond this relative misfit it
 * is not one pose, and angles computed from it would mean nothing. */
#define KIN_CLOSURE_TOL 1e-6

const char *kin_status_str(KinStatus s)
{
    switch (s) {
    case KIN_OK: return "ok";
    case KIN_BAD_INPUT: return "non-finite or out-of-range input";
    case KIN_UNREACHABLE: return "unreachable";
    case KIN_SINGULAR: return "singular";
    case KIN_OUTSIDE_LIMITS: return "outside the arm angle limits";
    case KIN_OUTSIDE_WORKSPACE: return "outside the workspace";
    }
    return "unknown status";
}

static void set_arm(KinInfo *info, int arm)
{
    if (info)
        info->arm = arm;
}

/* The elbow from cos and sin of the arm angle (kin_elbow, kin_forward_cs). */
static void elbow_cs(const RobotParameter *P, double c, double s, double E[3])
{
    E[0] = 0.0;
    E[1] = -P->l4 * s - P->l4r * c;
    E[2] = P->RAD + P->l4 * c - P->l4r * s;
}

void kin_elbow(const RobotParameter *P, double theta, double E[3])
{
    elbow_cs(P, cos(theta), sin(theta), E);
}

/* dE/dtheta and d2E/dtheta2 in arm coordinates, from c = cos theta, s = sin theta. */
static void elbow_derivatives(const RobotParameter *P, double c, double s, double dE[3],
                              double ddE[3])
{
    dE[0] = 0.0;
    dE[1] = -P->l4 * c + P->l4r * s;
    dE[2] = -P->l4 * s - P->l4r * c;
    ddE[0] = 0.0;
    ddE[1] = P->l4 * s + P->l4r * c;
    ddE[2] = -P->l4 * c + P->l4r * s;
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Virtual elbow of arm i in the base frame: the elbow moved radially inward by R_B, so
 * that the three forearms meet in the plate centre (thesis 3.1.1). */
static void virtual_elbow(const RobotParameter *P, int i, double c, double s, double C[3])
{
    double E[3];
    elbow_cs(P, c, s, E);
    E[2] -= P->lmitt;
    kin_from_arm(i, E, C);
}

/* Intersection of the three spheres |p - C_i| = l3, the lower (y < 0) root. Written
 * with the plane through the three centres so it holds for any base orientation. */
KinStatus kin_forward(const RobotParameter *P, const double theta[3], double p[3],
                      KinInfo *info)
{
    double c[3], s[3];
    set_arm(info, 0);
    if (!robot_all_finite(theta, 3))
        return KIN_BAD_INPUT;
    for (int k = 0; k < 3; k++) {
        s[k] = sin(theta[k]);
        c[k] = cos(theta[k]);
    }
    return kin_forward_cs(P, c, s, p, info);
}

KinStatus kin_forward_cs(const RobotParameter *P, const double c[3], const double s[3],
                         double p[3], KinInfo *info)
{
    double C[3][3], ex[3], ey[3], ez[3], t[3];
    double d, i_, j_, x, y, h2, n;
    int k;

    set_arm(info, 0);
    if (!robot_all_finite(c, 3) || !robot_all_finite(s, 3))
        return KIN_BAD_INPUT;
    for (k = 0; k < 3; k++)
        virtual_elbow(P, k, c[k], s[k], C[k]);

    /* Orthonormal frame: ex along C0->C1, ey in the centres' plane, ez its normal. */
    for (k = 0; k < 3; k++)
        ex[k] = C[1][k] - C[0][k];
    d = sqrt(dot3(ex, ex));
    if (d < KIN_COLLINEAR_EPS)
        return KIN_SINGULAR;
    for (k = 0; k < 3; k++) {
        ex[k] /= d;
        t[k] = C[2][k] - C[0][k];
    }
    i_ = dot3(ex, t);
    for (k = 0; k < 3; k++)
        ey[k] = t[k] - i_ * ex[k];
    n = sqrt(dot3(ey, ey));
    if (n < KIN_COLLINEAR_EPS)
        return KIN_SINGULAR; /* the three centres are collinear */
    for (k = 0; k < 3; k++)
        ey[k] /= n;
    j_ = dot3(ey, t);
    ez[0] = ex[1] * ey[2] - ex[2] * ey[1];
    ez[1] = ex[2] * ey[0] - ex[0] * ey[2];
    ez[2] = ex[0] * ey[1] - ex[1] * ey[0];

    /* Equal radii l3: the spheres' radical lines give x, y in the plane. */
    x = d / 2.0;
    y = (i_ * i_ + j_ * j_ - 2.0 * i_ * x) / (2.0 * j_);
    h2 = P->l3 * P->l3 - x * x - y * y;
    if (h2 < 0.0)
        return KIN_UNREACHABLE;
    {
        double h = sqrt(h2), q[3], r[3];
        for (k = 0; k < 3; k++) {
            q[k] = C[0][k] + x * ex[k] + y * ey[k] + h * ez[k];
            r[k] = C[0][k] + x * ex[k] + y * ey[k] - h * ez[k];
        }
        for (k = 0; k < 3; k++)
            p[k] = (q[1] < r[1]) ? q[k] : r[k];
    }
    return KIN_OK;
}

/* One arm: solve |B - E(theta)| = l3 for theta, elbow radially outward. The elbow lies
 * on a circle of radius L about the shoulder at angle q = theta + phi. */
static KinStatus inverse_arm(const RobotParameter *P, int i, const double p[3], double L,
                             double phi, double *theta)
{
    double pa[3], dy, dz, dx, K, rho, delta, q1, q2, q;
    kin_to_arm(i, p, pa);
    dx = pa[0];
    dy = pa[1];
    dz = pa[2] + P->lmitt - P->RAD;
    /* |D - L(0,-sin q, cos q)|^2 = l3^2  <=>  dy sin q - dz cos q = K */
    K = (P->l3 * P->l3 - dx * dx - dy * dy - dz * dz - L * L) / (2.0 * L);
    rho = sqrt(dy * dy + dz * dz);
    /* A point so far away that the squares overflow is out of reach as well. */
    if (!isfinite(K) || !isfinite(rho) || rho == 0.0 || fabs(K) > rho)
        return KIN_UNREACHABLE;
    delta = atan2(dz, dy);
    q1 = delta + asin(K / rho);
    q2 = delta + KIN_PI - asin(K / rho);
    /* Radially outward elbow: the larger z' = R_A + L cos q. */
    q = (cos(q1) >= cos(q2)) ? q1 : q2;
    q -= phi;
    *theta = atan2(sin(q), cos(q));
    return KIN_OK;
}

KinStatus kin_inverse_raw(const RobotParameter *P, const double p[3], double theta[3],
                          KinInfo *info)
{
    int i;
    /* the elbow's lever L and offset angle phi, the same for every arm: once per call */
    double L = sqrt(P->l4 * P->l4 + P->l4r * P->l4r), phi = atan2(P->l4r, P->l4);
    set_arm(info, 0);
    if (!robot_all_finite(p, 3))
        return KIN_BAD_INPUT;
    for (i = 0; i < 3; i++) {
        if (inverse_arm(P, i, p, L, phi, &theta[i]) != KIN_OK) {
            set_arm(info, i + 1);
            return KIN_UNREACHABLE;
        }
    }
    return KIN_OK;
}

KinStatus kin_inverse(const RobotParameter *P, const double p[3], double theta[3],
                      KinInfo *info)
{
    int i;
    KinStatus st = kin_inverse_raw(P, p, theta, info);
    if (st != KIN_OK)
        return st;
    for (i = 0; i < 3; i++) {
        if (theta[i] < P->ThetaMin || theta[i] > P->ThetaMax) {
            set_arm(info, i + 1);
            return KIN_OUTSIDE_LIMITS;
        }
    }
    return KIN_OK;
}

/* d = B - E of arm i in arm coordinates, E from c = cos theta, s = sin theta. */
static void forearm_vector_cs(const RobotParameter *P, int i, double c, double s,
                              const double p[3], double d[3])
{
    double B[3], E[3];
    int k;
    kin_to_arm(i, p, B);
    B[2] += P->lmitt;
    elbow_cs(P, c, s, E);
    for (k = 0; k < 3; k++)
        d[k] = B[k] - E[k];
}

static void forearm_vector(const RobotParameter *P, int i, double theta, const double p[3],
                           double d[3])
{
    forearm_vector_cs(P, i, cos(theta), sin(theta), p, d);
}

KinStatus kin_passive(const RobotParameter *P, const double theta[3], const double p[3],
                      KinPassive passive[3])
{
    double d[3][3];
    int i;
    if (!robot_all_finite(theta, 3) || !robot_all_finite(p, 3))
        return KIN_BAD_INPUT;
    /* All arms checked before any output is written: a refused pair leaves it untouched. */
    for (i = 0; i < 3; i++) {
        forearm_vector(P, i, theta[i], p, d[i]);
        if (!(fabs(sqrt(dot3(d[i], d[i])) - P->l3) <= KIN_CLOSURE_TOL * P->l3))
            return KIN_UNREACHABLE;
    }
    for (i = 0; i < 3; i++) {
        double sx = d[i][0] / P->l3;
        if (sx > 1.0) sx = 1.0;   /* rounding of a consistent pose only */
        if (sx < -1.0) sx = -1.0;
        passive[i].beta1 = asin(sx);
        passive[i].psi = atan2(-d[i][1], -d[i][2]);
        passive[i].beta2 = passive[i].psi - theta[i];
    }
    return KIN_OK;
}

/* Per arm: s . (v' - E' dtheta) = 0, so dtheta = s.v' / s.E'. The arm angles as their
 * cos c, sin s. */
static KinStatus joint_rates_cs(const RobotParameter *P, const double c[3], const double sn[3],
                                const double p[3], const double v[3], const double a[3],
                                double dtheta[3], double *ddtheta, KinInfo *info)
{
    int i, k;
    for (i = 0; i < 3; i++) {
        double s[3], va[3], dE[3], ddE[3], den;
        forearm_vector_cs(P, i, c[i], sn[i], p, s);
        kin_to_arm(i, v, va);
        elbow_derivatives(P, c[i], sn[i], dE, ddE);
        den = dot3(s, dE);
        if (fabs(den) < KIN_SINGULAR_EPS * P->l3 * P->l4) {
            set_arm(info, i + 1);
            return KIN_SINGULAR;
        }
        dtheta[i] = dot3(s, va) / den;
        if (ddtheta) {
            /* d/dt: |sdot|^2 + s.(a' - E'' dtheta^2 - E' ddtheta) = 0 */
            double aa[3], sd[3], num;
            kin_to_arm(i, a, aa);
            for (k = 0; k < 3; k++)
                sd[k] = va[k] - dE[k] * dtheta[i];
            num = dot3(sd, sd);
            for (k = 0; k < 3; k++)
                num += s[k] * (aa[k] - ddE[k] * dtheta[i] * dtheta[i]);
            ddtheta[i] = num / den;
        }
    }
    /* Finite inputs so large that a rate overflows (|v| ~ 1e300): refused, not passed on. */
    if (!robot_all_finite(dtheta, 3) || (ddtheta && !robot_all_finite(ddtheta, 3))) {
        set_arm(info, 0);
        return KIN_BAD_INPUT;
    }
    return KIN_OK;
}

/* joint_rates_cs from the angles: cos and sin once per arm. */
static KinStatus joint_rates(const RobotParameter *P, const double p[3], const double v[3],
                             const double a[3], const double theta[3], double dtheta[3],
                             double *ddtheta, KinInfo *info)
{
    double c[3], s[3];
    int i;
    for (i = 0; i < 3; i++) {
        c[i] = cos(theta[i]);
        s[i] = sin(theta[i]);
    }
    return joint_rates_cs(P, c, s, p, v, a, dtheta, ddtheta, info);
}

/* Both public rate functions: inputs checked, theta by IK, then the rates (a == NULL:
 * velocities only). */
static KinStatus rates_at(const RobotParameter *P, const double p[3], const double v[3],
                          const double a[3], double theta[3], double dtheta[3],
                          double *ddtheta, KinInfo *info)
{
    KinStatus st;
    if (!robot_all_finite(v, 3) || (a && !robot_all_finite(a, 3))) {
        set_arm(info, 0);
        return KIN_BAD_INPUT;
    }
    st = kin_inverse_raw(P, p, theta, info);
    if (st != KIN_OK)
        return st;
    return joint_rates(P, p, v, a, theta, dtheta, ddtheta, info);
}

KinStatus kin_joint_velocity(const RobotParameter *P, const double p[3], const double v[3],
                             double theta[3], double dtheta[3], KinInfo *info)
{
    return rates_at(P, p, v, NULL, theta, dtheta, NULL, info);
}

KinStatus kin_joint_acceleration(const RobotParameter *P, const double p[3],
                                 const double v[3], const double a[3], double theta[3],
                                 double dtheta[3], double ddtheta[3], KinInfo *info)
{
    return rates_at(P, p, v, a, theta, dtheta, ddtheta, info);
}

KinStatus kin_joint_acceleration_cs(const RobotParameter *P, const double c[3],
                                    const double s[3], const double p[3], const double v[3],
                                    const double a[3], double dtheta[3], double ddtheta[3],
                                    KinInfo *info)
{
    set_arm(info, 0);
    if (!robot_all_finite(c, 3) || !robot_all_finite(s, 3) || !robot_all_finite(p, 3) ||
        !robot_all_finite(v, 3) || !robot_all_finite(a, 3))
        return KIN_BAD_INPUT;
    return joint_rates_cs(P, c, s, p, v, a, dtheta, ddtheta, info);
}

KinStatus kin_workspace_check(const RobotParameter *P, const double p[3])
{
    if (!robot_all_finite(p, 3))
        return KIN_BAD_INPUT;
    if (p[0] * p[0] + p[2] * p[2] > P->WorkspaceRadius * P->WorkspaceRadius)
        return KIN_OUTSIDE_WORKSPACE;
    if (p[1] < P->WorkspaceYMin || p[1] > P->WorkspaceYMax)
        return KIN_OUTSIDE_WORKSPACE;
    return KIN_OK;
}
