/* exper_rig.h -- the test rig of the experiments: a twin with axis 1 under the experiment's
 * command (position or torque mode) and axes 2-4 switched off with their brakes holding them
 * at the start pose (the thesis detached them; here they are clamped), recorded per bus cycle
 * through the drive's status only. Internal to twin/experiments/. */
#ifndef EXPER_RIG_H
#define EXPER_RIG_H

#include "twin/experiments/exper.h"
#include "twin/twin.h"

#define RIG_T 4e-4          /* s: the bus cycle */
#define RIG_ROUND_TRIP 3    /* bus cycles from a command to the status measured on it */

/* The set values of axis 1 at time t since the run started (motor side). */
typedef struct RigRef {
    double s, v, a;        /* rad, rad/s, rad/s^2 */
    double torque_load;    /* N m: the feed-forward the experiment sends (0: none) */
} RigRef;
typedef int (*RigRefFn)(void *ctx, double t, RigRef *ref); /* 0, or -1: the reference failed */

/* One bus cycle's status of axis 1, with the reference of the command it answers. */
typedef struct RigSample {
    double t;              /* s: time of the command this status answers */
    RigRef ref;
    double s_act, v_act, torque_act, lag_error;
    double theta_m_true;   /* rad: the plant's motor angle at the same instant (step only) */
    unsigned status;
    int error_id;
} RigSample;

typedef struct ExperRig {
    Twin tw;
    DriveCommand cmd[DRIVE_AXES];
    DriveStatus st[DRIVE_AXES];
    double s0;             /* s_act of axis 1 when it was enabled */
    RigSample *rec;        /* the record of the last rig_run (malloc'd, rig_free frees it) */
    int nrec;
} ExperRig;

/* The drive table with the torque constant of axis 1 corrected by factor f (9.1's result,
 * what the engineer enters): torque_constant x f, speed_kv / f so the speed loop's torque
 * gain stays the tuned one (9.5). f = 1: unchanged. */
void rig_drive_corrected(const DriveParamSet *in, double f, DriveParamSet *out);
/* Twin at arm angle theta1 [rad] for axis 1 (others 0), axis 1 enabled in MODE with its brake
 * released and opened (torque mode: torque_load = torque), ready to run. 0, or -1 with why. */
int rig_start(ExperRig *g, const DriveParamSet *dp, const PlantParams *pp, double theta1,
              int mode, double torque, char *why, size_t nwhy);
/* Runs the reference for t_end seconds (position mode: s = s0 + ref.s), recording every bus
 * cycle. Stops early when the drive reports a fault. 0, or -1 with why (fault, reference). */
int rig_run(ExperRig *g, RigRefFn fn, void *ctx, double t_end, char *why, size_t nwhy);
void rig_free(ExperRig *g);

/* A trapezoidal speed profile, motor side: from rest at 0 in direction dir (+1 / -1) with
 * acceleration acc up to speed omega, d_const at that speed, then back to rest with acc. */
typedef struct Trapezoid {
    double dir, acc, omega, d_const;
    double j_ff;           /* kg m^2: torque_load = j_ff x the set acceleration (0: none) */
    double t1, t2, t3;     /* s: end of acceleration, of constant speed, of deceleration */
} Trapezoid;
void trapezoid_init(Trapezoid *p, double dir, double acc, double omega, double d_const,
                    double j_ff);
/* A RigRefFn. torque_load = j_ff a: the NC Test's acceleration feed-forward with the
 * engineer's inertia, so the axis follows the ramps without saturating the torque (the
 * measurement is the drive's total torque, feed-forward or not). */
int trapezoid_ref(void *ctx, double t, RigRef *ref);

/* Mean torque_act over the samples answering commands at constant speed of a trapezoid whose
 * actual position is within +-w [rad] of s_mid (motor, relative to s0), at least settle [s]
 * after the acceleration ended, less j [kg m^2] times the window's mean actual acceleration.
 * Returns the number of samples used (0: none). */
int rig_mean_torque_window(const ExperRig *g, const Trapezoid *p, double s_mid, double w,
                           double settle, double j, double *mean);

/* The plant's truths (from the plant file: the comparison's only source). */
double truth_holding_torque(const RobotParameter *P);   /* N m motor, axis 1 at home, static */
double truth_inertia(const RobotParameter *P);          /* kg m^2 motor side, M_11(0) / r^2 */

#endif
