/* soak_check.h -- the soak's invariants on one bus instant, read from the process variables
 * and the twin's plant (never from the application's own verdicts only): every published
 * REAL / LREAL finite, the motor torques within MotorTorqueMax, the TCP (FK of the plant's
 * arm angles) inside the workspace cylinder, and a violation record with the instant. */
#ifndef SOAK_CHECK_H
#define SOAK_CHECK_H

#include <stdint.h>

#include "plc_runtime/plc_runtime.h"
#include "robot/robot_param.h"
#include "tests/soak/soak.h"

/* The bounds (tests/soak/README.md justifies each). */
#define SOAK_TORQUE_TOL_NM 1e-9   /* the drives clip the current at torque_max / kt: rounding only */
#define SOAK_WS_TOL_M 1e-3        /* m: tracking (the reference moves' largest TCP error 1.4e-4 m
                                   * at 160 m/s^2 with the parameter feed-forward, x 7) */

typedef struct SoakCheck {
    SoakStats *st;
    PlcRuntime *rt;
    const RobotParameter *plant;   /* the true robot (the twin's) */
    double torque_limit_nm;        /* MotorTorqueMax + SOAK_TORQUE_TOL_NM */
    double ws_tol_m;
    uint64_t pv_checked;           /* variables scanned for non-finite values */
} SoakCheck;

#define SOAK_VIOLATIONS_SHOWN 50   /* printed on stderr as they happen; all are counted */

/* A violation at runtime time t_ns: counted; the first one's text kept (soak.h), the first
 * SOAK_VIOLATIONS_SHOWN printed on stderr. */
void soak_violation(SoakStats *st, int64_t t_ns, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Every REAL / LREAL of every process variable finite (the documented infinities allowed:
 * Axis_03.config.s_min / s_max, axis 4 has no arm limit). */
void soak_check_finite(SoakCheck *c, int64_t t_ns);

/* The plant at this instant: the motor torques against the limit; the TCP against the
 * cylinder plus tol_m (the caller's allowance: SOAK_WS_TOL_M, or a stop's). Returns the
 * TCP's distance outside the cylinder (<= 0 inside). */
double soak_check_plant(SoakCheck *c, int64_t t_ns, const double theta[4], const double tau_m[4],
                        double tol_m, double p[3]);

/* How far p lies outside P's workspace cylinder (m; negative inside). */
double soak_ws_excess(const RobotParameter *P, const double p[3]);

#endif
