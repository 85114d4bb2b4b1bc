/* sync_stop.h -- the bus master's path-keeping (synchronised) safe stop: when the PLC stops
 * cycling (service mode) the twin's I/O driver takes every axis' last set position and set
 * speed from the frames class #1 handed over and sends, in its own bus cycle, the set positions
 * of one common time-scaled ramp, so that every axis reaches zero speed at the same instant.
 *
 * The ramp (motor side, t from the bus cycle that took the last fresh frame):
 *   T_s = max_i |v_i| / a_q,i, rounded up to a whole number N of bus cycles (T_s = N T),
 *   s_i(t) = s_i0 + v_i (t - t^2 / (2 T_s)) for t <= T_s, then s_i0 + v_i T_s / 2.
 * Every axis keeps the ratio of its speed to the others' (the joint-space direction of the
 * motion), decelerates at |v_i| / T_s <= a_q,i and stands at the same sample: in bus samples
 * the set speed (s(jT) - s((j-1)T)) / T is v_i (1 - (2j - 1) / (2N)) for j = 1..N and exactly 0
 * from j = N + 1 on, for every axis. The joint-space path is the straight segment from s0 along
 * v, so the TCP follows the path's tangent up to FK's second-order term (tests/soak/README.md,
 * finding 8, derives the bound).
 *
 * The history (sync_stop_observe, every bus cycle outside service mode): the frame of a bus
 * cycle whose four set positions equal the previous one's is not a new hand-over (a class-#1
 * cycle that ended late, or the robot at rest); the set speed is measured only from two fresh
 * frames of consecutive bus cycles, the start position is the latest fresh frame. A plan needs
 * a measured speed and a fresh frame at most SYNC_STOP_STALE_MAX bus cycles old: else (the PLC
 * had stopped moving the axes, or never did) the caller falls back to the drives' own quick stop.
 *
 * Plain struct, no heap, closed-form samples (no loop over the ramp's length): cyclic-safe. */
#ifndef SYNC_STOP_H
#define SYNC_STOP_H

#include <stdint.h>

#include "drive/drive_frame.h"

/* Bus cycles a latest fresh frame may be old for a plan (a class-#1 overrun leaves one or two
 * stale frames before service mode: 4 is 1.6 ms; older, the PLC was not moving the axes). */
#define SYNC_STOP_STALE_MAX 4u
/* Bus cycles the ramp's end position is sent before the drives are told QUICKSTOP (their own
 * stop's end: hold, brake, off): one, so the set speed the drive sees is 0 first. */
#define SYNC_STOP_SETTLE 1u

typedef struct SyncStop {
    /* history (outside service mode) */
    double s_last[DRIVE_AXES];   /* rad: the latest fresh frame's set positions */
    double v_last[DRIVE_AXES];   /* rad/s: the latest measured set speed */
    uint32_t age;                /* bus cycles since s_last was taken (0: this one) */
    int have_last, have_speed;
    /* the plan (service mode) */
    int planned;
    double s0[DRIVE_AXES], v0[DRIVE_AXES]; /* rad, rad/s: the ramp's start */
    double t_s;                  /* s: the common stop time N T */
    uint32_t n;                  /* N, bus cycles of the ramp */
    uint32_t j;                  /* the sample the next call of sync_stop_next sends */
    double bus_s;                /* s: T */
} SyncStop;

/* Empty history (before the first frame, and after service mode was left). */
void sync_stop_reset(SyncStop *s);
/* One bus cycle outside service mode: the set positions of the frame the bus takes. */
void sync_stop_observe(SyncStop *s, const double s_set[DRIVE_AXES], double bus_s);
/* At the first service-mode bus cycle: plan the ramp with the drives' quick-stop decelerations
 * a_q [rad/s^2] (each > 0). 0, or -1 when it cannot (no measured speed, the last fresh frame
 * older than SYNC_STOP_STALE_MAX, a value not finite, an a_q not > 0): nothing planned. */
int sync_stop_plan(SyncStop *s, const double a_q[DRIVE_AXES]);
/* The set position of axis i at sample j (t = j T) of the plan. */
double sync_stop_position(const SyncStop *s, int i, uint32_t j);
/* The next bus cycle of the plan: the four set positions to send; returns 1 once the ramp's
 * end has been sent for SYNC_STOP_SETTLE bus cycles (then the drives' own quick-stop end). */
int sync_stop_next(SyncStop *s, double s_set[DRIVE_AXES]);

#endif
