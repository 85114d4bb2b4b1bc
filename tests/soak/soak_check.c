/* soak_check.c -- the soak's per-instant invariants on the process variables (a walk over
 * every declared variable's type for REAL / LREAL members) and on the twin's plant (motor
 * torque, FK of the arm angles against the workspace cylinder). */
#include "tests/soak/soak_check.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "plc_runtime/plc_client.h"
#include "robot/kinematics.h"

void soak_violation(SoakStats *st, int64_t t_ns, const char *fmt, ...)
{
    if (st->violations++ < SOAK_VIOLATIONS_SHOWN) {
        char what[SOAK_TEXT_MAX - 64], line[SOAK_TEXT_MAX];
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(what, sizeof what, fmt, ap);
        va_end(ap);
        snprintf(line, sizeof line, "t = %.4f s (bus instant %lld): %s", (double)t_ns * 1e-9,
                 (long long)(t_ns / 400000), what);
        if (st->violations == 1)
            snprintf(st->first_violation, sizeof st->first_violation, "%s", line);
        fprintf(stderr, "soak: violation (seed %llu): %s\n", (unsigned long long)st->seed, line);
    }
}

/* Documented infinities: the 4th axis has no arm limit (tasks/README.md, Axis_0i.config). */
static int infinity_allowed(const char *path)
{
    return strcmp(path, "Axis_03.config.s_min") == 0 || strcmp(path, "Axis_03.config.s_max") == 0;
}

/* Walks t at v; path names the part. Bounded by the type (descriptors are finite trees). */
static void walk(SoakCheck *c, int64_t t_ns, const PlcType *t, const unsigned char *v, char *path,
                 size_t len, size_t cap)
{
    double x;
    switch (t->kind) {
    case PLC_T_LREAL:
    case PLC_T_REAL:
        if (t->kind == PLC_T_LREAL)
            memcpy(&x, v, sizeof x);
        else {
            float f;
            memcpy(&f, v, sizeof f);
            x = f;
        }
        if (isnan(x) || (isinf(x) && !infinity_allowed(path)))
            soak_violation(c->st, t_ns, "%s = %g (not finite)", path, x);
        return;
    case PLC_T_ARRAY: {
        size_t es = plc_type_size(t->elem);
        for (uint32_t i = 0; i < t->count; i++) {
            snprintf(path + len, cap - len, "[%ld]", (long)t->lower + (long)i);
            walk(c, t_ns, t->elem, v + i * es, path, strlen(path), cap);
        }
        path[len] = '\0';
        return;
    }
    case PLC_T_STRUCT:
        for (uint32_t i = 0; i < t->nmembers; i++) {
            snprintf(path + len, cap - len, ".%s", t->members[i].name);
            walk(c, t_ns, t->members[i].type, v + t->members[i].offset, path, strlen(path), cap);
        }
        path[len] = '\0';
        return;
    default:
        return;
    }
}

/* 1 when t at v holds a non-finite REAL / LREAL (no names: the fast path of every instant). */
static int any_nonfinite(const PlcType *t, const unsigned char *v)
{
    double x;
    float f;
    switch (t->kind) {
    case PLC_T_LREAL:
        memcpy(&x, v, sizeof x);
        return !isfinite(x);
    case PLC_T_REAL:
        memcpy(&f, v, sizeof f);
        return !isfinite(f);
    case PLC_T_ARRAY: {
        size_t es = plc_type_size(t->elem);
        for (uint32_t i = 0; i < t->count; i++)
            if (any_nonfinite(t->elem, v + i * es))
                return 1;
        return 0;
    }
    case PLC_T_STRUCT:
        for (uint32_t i = 0; i < t->nmembers; i++)
            if (any_nonfinite(t->members[i].type, v + t->members[i].offset))
                return 1;
        return 0;
    default:
        return 0;
    }
}

void soak_check_finite(SoakCheck *c, int64_t t_ns)
{
    static unsigned char buf[1 << 16];
    char path[256];
    int n = plc_client_count(c->rt);
    for (int pv = 0; pv < n; pv++) {
        PlcPvInfo info;
        /* what the application and the twin publish; the operator's own inputs
         * (Main1.command, Main1.param_request) carry the NaNs it sends on purpose */
        if (plc_client_info(c->rt, pv, &info) != PLC_OK || info.size > sizeof buf ||
            info.owner_class == PLC_OWNER_EXTERNAL)
            continue;
        if (plc_client_read(c->rt, pv, info.type, buf) != PLC_OK)
            continue;
        c->pv_checked++;
        if (!any_nonfinite(info.type, buf))
            continue;
        snprintf(path, sizeof path, "%s", info.name);   /* names it, or finds it allowed */
        walk(c, t_ns, info.type, buf, path, strlen(path), sizeof path);
    }
}

double soak_ws_excess(const RobotParameter *P, const double p[3])
{
    double r = hypot(p[0], p[2]) - P->WorkspaceRadius;
    double lo = P->WorkspaceYMin - p[1], hi = p[1] - P->WorkspaceYMax;
    return fmax(r, fmax(lo, hi));
}

double soak_check_plant(SoakCheck *c, int64_t t_ns, const double theta[4], const double tau_m[4],
                        double tol_m, double p[3])
{
    for (int i = 0; i < 4; i++) {
        double a = fabs(tau_m[i]);
        if (!isfinite(tau_m[i]) || a > c->torque_limit_nm)
            soak_violation(c->st, t_ns, "motor %d torque %.6g N m over the limit %.6g N m", i + 1,
                           tau_m[i], c->torque_limit_nm);
        if (a > c->st->max_torque_nm)
            c->st->max_torque_nm = a;
    }
    if (kin_forward(c->plant, theta, p, NULL) != KIN_OK) {
        soak_violation(c->st, t_ns, "no TCP: FK of the plant's arm angles (%.6g, %.6g, %.6g) rad "
                       "has no answer", theta[0], theta[1], theta[2]);
        return INFINITY;
    }
    double e = soak_ws_excess(c->plant, p);
    if (e > tol_m)
        soak_violation(c->st, t_ns, "TCP (%.5f, %.5f, %.5f) m is %.3g m outside the workspace "
                       "(allowance %.3g m)", p[0], p[1], p[2], e, tol_m);
    return e;
}
