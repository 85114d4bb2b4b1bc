/* param_validate.c -- the validator every parameter set passes before it is put in force:
 * per-field signs by kind, orderings, geometric sanity, a solvable home pose, the 4th-axis
 * shaft range and a workspace that the arms reach within their limits. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "robot/kinematics.h"
#include "params/param_validate.h"
#include "params/param_ranges.h"

#define PV_PI 3.14159265358979323846

/* The field NAME (its section from the table, unique by name) is at fault: code and why. */
static int fail_code(ParseError *err, ParseErrorCode code, const char *name, const char *fmt,
                     va_list ap)
{
    const RobotParamField *f = robot_param_find(NULL, name);
    char reason[PARSE_ERROR_REASON_MAX];
    vsnprintf(reason, sizeof(reason), fmt, ap);
    parse_error_set(err, code, NULL, 0, f ? f->section : "?", name, "%s", reason);
    return -1;
}

/* One field's own value is wrong. */
static int fail_value(ParseError *err, const char *name, const char *fmt, ...)
    PARSE_PRINTF(3, 4);
static int fail_value(ParseError *err, const char *name, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fail_code(err, PARSE_ERR_VALUE, name, fmt, ap);
    va_end(ap);
    return -1;
}

/* The field's value does not fit the others (ordering, geometry, workspace). */
static int fail(ParseError *err, const char *name, const char *fmt, ...) PARSE_PRINTF(3, 4);
static int fail(ParseError *err, const char *name, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fail_code(err, PARSE_ERR_INVALID, name, fmt, ap);
    va_end(ap);
    return -1;
}

/* --- per field --------------------------------------------------------------------- */

static int check_fields(const RobotParameter *P, ParseError *err)
{
    int i;
    for (i = 0; i < robot_param_field_count; i++) {
        const RobotParamField *f = &robot_param_fields[i];
        double v = robot_param_get(P, f);
        int positive = f->kind == PARAM_LENGTH || f->kind == PARAM_MASS ||
                       f->kind == PARAM_RATIO || f->kind == PARAM_SPEED;
        int nonnegative = f->kind == PARAM_INERTIA || f->kind == PARAM_TORQUE;
        if (!isfinite(v))
            return fail_value(err, f->name, "not a finite number (%g)", v);
        if (positive && !(v > 0.0))
            return fail_value(err, f->name, "must be > 0 %s (got %.17g)", f->unit, v);
        if (nonnegative && v < 0.0)
            return fail_value(err, f->name, "must be >= 0 %s (got %.17g)", f->unit, v);
    }
    /* The limits whose zero makes the robot unusable: a torque limit of 0 N m moves no axis
     * (every other limit is a speed, a length or an angle pair, checked > 0 or ordered). */
    if (!(P->MotorTorqueMax > 0.0))
        return fail_value(err, "MotorTorqueMax", "must be > 0 N m: a zero torque limit moves no "
                          "axis (got %.17g)", P->MotorTorqueMax);
    return 0;
}

/* --- orderings ----------------------------------------------------------------------- */

static int check_orderings(const RobotParameter *P, ParseError *err)
{
    if (P->ThetaMin >= P->ThetaMax)
        return fail(err, "ThetaMin", "must be below limits.ThetaMax (%g >= %g)", P->ThetaMin,
                    P->ThetaMax);
    if (P->FrictionSpeed2 <= P->FrictionSpeed1)
        return fail(err, "FrictionSpeed2",
                    "speed breakpoints must increase strictly (FrictionSpeed1 %g, "
                    "FrictionSpeed2 %g)", P->FrictionSpeed1, P->FrictionSpeed2);
    if (P->FrictionSpeed3 <= P->FrictionSpeed2)
        return fail(err, "FrictionSpeed3",
                    "speed breakpoints must increase strictly (FrictionSpeed2 %g, "
                    "FrictionSpeed3 %g)", P->FrictionSpeed2, P->FrictionSpeed3);
    if (P->WorkspaceYMin >= P->WorkspaceYMax)
        return fail(err, "WorkspaceYMin", "must be below workspace.WorkspaceYMax (%g >= %g)",
                    P->WorkspaceYMin, P->WorkspaceYMax);
    if (P->WorkspaceYMax >= 0.0)
        return fail(err, "WorkspaceYMax",
                    "the workspace must lie below the base plate, y < 0 (got %g m)",
                    P->WorkspaceYMax);
    return 0;
}

/* --- geometric sanity -------------------------------------------------------------- */

static int check_geometry(const RobotParameter *P, ParseError *err)
{
    if (P->l4center > P->l4)
        return fail(err, "l4center", "the mass centre must lie on the upper arm "
                    "(l4center %g > l4 %g m)", P->l4center, P->l4);
    if (2.0 * P->lspring > P->l3)
        return fail(err, "lspring", "both springs must lie on the forearm "
                    "(2 lspring = %g > l3 %g m)", 2.0 * P->lspring, P->l3);
    if (P->Middle11center > P->Middle11)
        return fail(err, "Middle11center", "the mass centre must lie on the upper shaft part "
                    "(Middle11center %g > Middle11 %g m)", P->Middle11center, P->Middle11);
    if (P->Middle12center > P->Middle12)
        return fail(err, "Middle12center", "the mass centre must lie on the lower shaft part "
                    "(Middle12center %g > Middle12 %g m)", P->Middle12center, P->Middle12);
    return 0;
}

/* Home (all theta = 0): the virtual elbows (thesis 3.1.1) sit on a circle of radius
 * RAD + l4 - lmitt, so the forearms close only when l3 exceeds that radius. */
static int check_home(const RobotParameter *P, ParseError *err)
{
    static const double home[3] = {0.0, 0.0, 0.0};
    double p[3];
    KinInfo info;
    KinStatus st = kin_forward(P, home, p, &info);
    if (st == KIN_SINGULAR)
        return fail(err, "lmitt", "home position (all theta = 0) is singular: the elbows "
                    "coincide (RAD + l4 - lmitt = %g m)", P->RAD + P->l4 - P->lmitt);
    if (st != KIN_OK)
        return fail(err, "l3", "home position (all theta = 0) has no forward-kinematics "
                    "solution (%s): l3 %g m must exceed RAD + l4 - lmitt = %g m",
                    kin_status_str(st), P->l3, P->RAD + P->l4 - P->lmitt);
    return 0;
}

/* --- 4th axis ------------------------------------------------------------------------ */

/* |D - A| with A = (0, Middleheight, 0), D = p + (0, Middle2, 0) is sqrt(rho^2 + h^2),
 * rho the horizontal radius of p and h = y + Middle2 - Middleheight: the nearest workspace
 * point is on the axis at the y of smallest |h|, the farthest on the rim at the y of
 * largest |h|. Both extremes exactly, no sampling needed (MODEL.md body 6). */
static int check_shaft(const RobotParameter *P, ParseError *err)
{
    double off = P->Middle2 - P->Middleheight;
    double h_lo = P->WorkspaceYMin + off, h_hi = P->WorkspaceYMax + off;
    double y_near, h_near, y_far, h_far, d_min, d_max;
    double longest = fmax(P->Middle11, P->Middle12), total = P->Middle11 + P->Middle12;

    if (h_lo <= 0.0 && h_hi >= 0.0) {
        y_near = -off;
        h_near = 0.0;
    } else if (fabs(h_lo) < fabs(h_hi)) {
        y_near = P->WorkspaceYMin;
        h_near = h_lo;
    } else {
        y_near = P->WorkspaceYMax;
        h_near = h_hi;
    }
    if (fabs(h_lo) >= fabs(h_hi)) {
        y_far = P->WorkspaceYMin;
        h_far = h_lo;
    } else {
        y_far = P->WorkspaceYMax;
        h_far = h_hi;
    }
    d_min = fabs(h_near);
    d_max = hypot(P->WorkspaceRadius, h_far);
    if (d_min < longest)
        return fail(err, P->Middle11 >= P->Middle12 ? "Middle11" : "Middle12",
                    "4th-axis shaft cannot shorten enough: the nearest workspace point "
                    "(0, %g, 0) needs |D - A| = %g m < max(Middle11, Middle12) = %g m",
                    y_near, d_min, longest);
    if (d_max > total)
        return fail(err, P->Middle11 < P->Middle12 ? "Middle11" : "Middle12",
                    "4th-axis shaft cannot extend enough: the farthest workspace point "
                    "(%g, %g, 0) needs |D - A| = %g m > Middle11 + Middle12 = %g m",
                    P->WorkspaceRadius, y_far, d_max, total);
    return 0;
}

/* --- workspace reachability ------------------------------------------------------------
 * Each arm angle theta_i(p) is a smooth function on the cylinder, and its gradient (row i
 * of the inverse Jacobian) never vanishes where the arm is regular, so its extremes lie
 * on the boundary: the side and the two discs. Those are sampled densely (rims belong to
 * the discs), the inside on a coarser grid that only guards reachability. A smooth
 * extreme falls between samples and is missed only to second order, 0.5*|d2theta/dp2|*h^2:
 * with |d2theta/dp2| of order 10 rad/m^2 (default geometry) and h <= 8 mm (2 deg of arc at
 * R = 0.45 m, 1/8 of the radius, 1/8 of the height) below 4e-4 rad (2.7e-4 measured for
 * the defaults, whose margin is 1.6e-3 rad). Then a compass search from the extreme
 * sample of each arm on each face closes that gap to a step of 1e-10 m, so a limit is
 * checked against the extreme itself (another local extreme on the same face keeps the
 * second-order bound). No good set is rejected: every point tried is a workspace point.
 * Points: side 7*180 + discs 2*(1 + 8*180) + inside 7*(1 + 7*45) = 6354, and at most
 * 18 searches of ~100 points: about 7 ms. */
#define WS_ANGLES 180       /* samples per circle on the boundary (2 deg) */
#define WS_ANGLES_INNER 45  /* samples per circle inside (8 deg) */
#define WS_RINGS 8          /* radial divisions of a disc */
#define WS_LEVELS 8         /* vertical divisions of the side */
#define WS_SEARCH_STEPS 400 /* bound of one pattern search (it needs ~100) */
#define WS_SEARCH_TOL 1e-10 /* m, final step of the pattern search */

typedef enum WsFailure { WS_FINE, WS_LIMITS, WS_SINGULAR, WS_UNREACHABLE } WsFailure;

/* Where a point lies; (u, v) are its coordinates on that face. */
typedef enum WsFace {
    WS_SIDE,   /* u = azimuth, v = y */
    WS_BOTTOM, /* u = azimuth, v = radius, y = WorkspaceYMin */
    WS_TOP,    /* u = azimuth, v = radius, y = WorkspaceYMax */
    WS_INSIDE, /* u = azimuth, v = radius, y given */
    WS_FACES
} WsFace;

static const char *const ws_face_field[WS_FACES] = {
    "WorkspaceRadius", "WorkspaceYMin", "WorkspaceYMax", "WorkspaceRadius"};

typedef struct WsExtreme {
    int valid;
    double u, v, theta;
} WsExtreme;

typedef struct WsScan {
    const RobotParameter *P;
    WsFailure worst;      /* the most serious failure found so far */
    const char *field;    /* workspace field bounding the failing point */
    double p[3];
    int arm;
    double theta;
    WsExtreme low[3][3], high[3][3]; /* [face][arm], boundary faces only */
} WsScan;

static void ws_record(WsScan *s, WsFailure what, const char *field, const double p[3],
                      int arm, double theta)
{
    if (what <= s->worst)
        return; /* keep the first point of the most serious kind */
    s->worst = what;
    s->field = field;
    memcpy(s->p, p, sizeof(s->p));
    s->arm = arm;
    s->theta = theta;
}

/* The point of FACE at (u, v), v clamped to the face; y is used by WS_INSIDE only. */
static void ws_face_point(const RobotParameter *P, WsFace face, double u, double *v,
                          double y, double p[3])
{
    double r = P->WorkspaceRadius;
    if (face == WS_SIDE) {
        *v = fmin(fmax(*v, P->WorkspaceYMin), P->WorkspaceYMax);
        y = *v;
    } else {
        *v = fmin(fmax(*v, 0.0), P->WorkspaceRadius);
        r = *v;
        if (face == WS_BOTTOM)
            y = P->WorkspaceYMin;
        else if (face == WS_TOP)
            y = P->WorkspaceYMax;
    }
    p[0] = r * cos(u);
    p[1] = y;
    p[2] = r * sin(u);
}

static void ws_limits(WsScan *s, const double p[3], const double theta[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        if (theta[i] > s->P->ThetaMax)
            ws_record(s, WS_LIMITS, "ThetaMax", p, i + 1, theta[i]);
        else if (theta[i] < s->P->ThetaMin)
            ws_record(s, WS_LIMITS, "ThetaMin", p, i + 1, theta[i]);
    }
}

/* Keeps, per face and arm, the sample with the smallest and the largest angle. */
static void ws_track(WsScan *s, WsFace face, double u, double v, const double theta[3])
{
    int i;
    for (i = 0; i < 3; i++) {
        WsExtreme *lo = &s->low[face][i], *hi = &s->high[face][i];
        if (!lo->valid || theta[i] < lo->theta) {
            lo->valid = 1;
            lo->u = u;
            lo->v = v;
            lo->theta = theta[i];
        }
        if (!hi->valid || theta[i] > hi->theta) {
            hi->valid = 1;
            hi->u = u;
            hi->v = v;
            hi->theta = theta[i];
        }
    }
}

static void ws_point(WsScan *s, WsFace face, double u, double v, double y)
{
    static const double vel[3] = {0.0, -1.0, 0.0}; /* any velocity: singularity is in J */
    double p[3], theta[3], theta_v[3], dtheta[3];
    KinInfo info, info_v;
    KinStatus st;

    ws_face_point(s->P, face, u, &v, y, p);
    st = kin_inverse(s->P, p, theta, &info);
    if (st != KIN_OK && st != KIN_OUTSIDE_LIMITS) {
        ws_record(s, WS_UNREACHABLE, ws_face_field[face], p, info.arm, 0.0);
        return;
    }
    if (kin_joint_velocity(s->P, p, vel, theta_v, dtheta, &info_v) != KIN_OK) {
        ws_record(s, WS_SINGULAR, ws_face_field[face], p, info_v.arm, 0.0);
        return;
    }
    ws_limits(s, p, theta);
    if (face != WS_INSIDE)
        ws_track(s, face, u, v, theta);
}

static void ws_circle(WsScan *s, WsFace face, double v, double y, int n)
{
    int k;
    if (face != WS_SIDE && v == 0.0) {
        ws_point(s, face, 0.0, 0.0, y);
        return;
    }
    for (k = 0; k < n; k++)
        ws_point(s, face, 2.0 * PV_PI * k / n, v, y);
}

static void ws_scan(WsScan *s)
{
    const RobotParameter *P = s->P;
    double R = P->WorkspaceRadius, y0 = P->WorkspaceYMin, y1 = P->WorkspaceYMax;
    int j, k;

    for (j = 1; j < WS_LEVELS; j++)
        ws_circle(s, WS_SIDE, y0 + (y1 - y0) * j / WS_LEVELS, 0.0, WS_ANGLES);
    for (k = 0; k <= WS_RINGS; k++) {
        ws_circle(s, WS_BOTTOM, R * k / WS_RINGS, 0.0, WS_ANGLES);
        ws_circle(s, WS_TOP, R * k / WS_RINGS, 0.0, WS_ANGLES);
    }
    for (j = 1; j < WS_LEVELS; j++)
        for (k = 0; k < WS_RINGS; k++)
            ws_circle(s, WS_INSIDE, R * k / WS_RINGS, y0 + (y1 - y0) * j / WS_LEVELS,
                      WS_ANGLES_INNER);
}

/* Compass search on FACE for the extreme (sign +1: largest, -1: smallest) of arm I's
 * angle, from the best sample E, steps starting at the sample spacing and halving when
 * no neighbour improves. A point found unreachable on the way is a failure. */
static void ws_refine(WsScan *s, WsFace face, int i, int sign, const WsExtreme *e)
{
    static const double dir[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    const RobotParameter *P = s->P;
    double R = P->WorkspaceRadius;
    double du = 2.0 * PV_PI / WS_ANGLES;
    double dv = face == WS_SIDE ? (P->WorkspaceYMax - P->WorkspaceYMin) / WS_LEVELS
                                : R / WS_RINGS;
    double u = e->u, v = e->v, best = e->theta, p[3], theta[3];
    int n, k;
    KinInfo info;

    for (n = 0; n < WS_SEARCH_STEPS && (dv > WS_SEARCH_TOL || du * R > WS_SEARCH_TOL); n++) {
        int moved = 0;
        for (k = 0; k < 4; k++) {
            double uu = u + dir[k][0] * du, vv = v + dir[k][1] * dv;
            ws_face_point(P, face, uu, &vv, 0.0, p);
            if (kin_inverse_raw(P, p, theta, &info) != KIN_OK) {
                ws_record(s, WS_UNREACHABLE, ws_face_field[face], p, info.arm, 0.0);
                return;
            }
            if (sign * (theta[i] - best) > 0.0) {
                best = theta[i];
                u = uu;
                v = vv;
                moved = 1;
            }
        }
        if (!moved) {
            du *= 0.5;
            dv *= 0.5;
        }
    }
    ws_face_point(P, face, u, &v, 0.0, p);
    if (kin_inverse_raw(P, p, theta, &info) == KIN_OK)
        ws_limits(s, p, theta);
}

static void ws_refine_extremes(WsScan *s)
{
    int face, i;
    for (face = WS_SIDE; face < WS_INSIDE && s->worst == WS_FINE; face++)
        for (i = 0; i < 3 && s->worst == WS_FINE; i++) {
            if (s->high[face][i].valid)
                ws_refine(s, (WsFace)face, i, +1, &s->high[face][i]);
            if (s->low[face][i].valid && s->worst == WS_FINE)
                ws_refine(s, (WsFace)face, i, -1, &s->low[face][i]);
        }
}

static int check_workspace(const RobotParameter *P, ParseError *err)
{
    WsScan s;
    memset(&s, 0, sizeof(s));
    s.P = P;
    s.worst = WS_FINE;
    ws_scan(&s);
    ws_refine_extremes(&s);
    switch (s.worst) {
    case WS_FINE:
        return 0;
    case WS_UNREACHABLE:
        return fail(err, s.field, "workspace point (%.6g, %.6g, %.6g) is unreachable by arm %d",
                    s.p[0], s.p[1], s.p[2], s.arm);
    case WS_SINGULAR:
        return fail(err, s.field, "inverse Jacobian singular at workspace point "
                    "(%.6g, %.6g, %.6g), arm %d", s.p[0], s.p[1], s.p[2], s.arm);
    case WS_LIMITS:
        return fail(err, s.field, "workspace point (%.6g, %.6g, %.6g) needs arm %d at "
                    "%.9g rad, outside [ThetaMin %.9g, ThetaMax %.9g]", s.p[0], s.p[1],
                    s.p[2], s.arm, s.theta, P->ThetaMin, P->ThetaMax);
    }
    return 0;
}

int robot_param_validate(const RobotParameter *param, ParseError *err)
{
    if (check_fields(param, err) || param_ranges_check(param, err) || check_orderings(param, err) ||
        check_geometry(param, err) || check_home(param, err) || check_workspace(param, err) ||
        check_shaft(param, err))
        return -1;
    parse_error_set(err, PARSE_OK, NULL, 0, NULL, NULL, "ok");
    return 0;
}
