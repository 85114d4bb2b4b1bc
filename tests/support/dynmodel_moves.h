/* dynmodel_moves.h -- the thesis reference moves of MODEL.md (chapter 9.6) in joint space,
 * for the dynamic-model tests, figures, benchmark and the IDA reference: plate path from
 * robot/path.h, θ1..3 from kin_joint_acceleration, θ4 a quintic 0 -> 0.5 rad of its own
 * (over the PTP end time, over 0.25 s on the circle) so the 4th axis is exercised too.
 * Home is FK(θ = 0) of the set in use; the targets are tests/support/reference.h's. */
#ifndef DYNMODEL_MOVES_H
#define DYNMODEL_MOVES_H

#include "robot/robot_param.h"
#include "robot/path.h"

typedef enum DynMoveId {
    DYN_MOVE_REST = 0,  /* hold home */
    DYN_MOVE_PTP80,     /* home -> (-0.1, -0.75, 0.3) at 80 m/s² */
    DYN_MOVE_PTP100,    /* the same at 100 m/s² */
    DYN_MOVE_PTP160,    /* home -> (0.3, -0.8, 0.0) at 160 m/s² */
    DYN_MOVE_CIRCLE,    /* circle about (0, -0.7, 0), r = 0.2, zx-plane, from rest at
                           phi = 0 up to 16 rad/s with 800 rad/s² (cubic), then on */
    DYN_MOVE_COUNT
} DynMoveId;

#define DYN_MOVE_THETA4 0.5        /* rad, end angle of the 4th-axis profile */
#define DYN_MOVE_CIRCLE_T4 0.25    /* s, duration of the 4th-axis profile on the circle */

typedef struct DynMove {
    DynMoveId id;
    const RobotParameter *P;
    PathSegment seg;
    double t_move;   /* s, end of the motion (PTP end time; circle: its ramp) */
    double t_end;    /* s, end of the sampled span */
    double t4;       /* s, duration of the θ4 profile (0: θ4 stays 0) */
} DynMove;

const char *dynmodel_move_name(DynMoveId id);

/* t_end <= 0 picks the default span: PTP end time + 0.05 s, the circle 0.5 s (ramp and a
 * full turn), rest 0.5 s. Returns 0, or -1 for a bad id, a NULL P, a set without a home
 * pose or a path error. */
int dynmodel_move_init(DynMove *m, DynMoveId id, const RobotParameter *P, double t_end);

/* θ, θ̇, θ̈ at time t (an IdaJointFn: ctx is the DynMove). Returns 0, or -1 when t is
 * outside [0, t_end + 1 s] or the kinematics fails. */
int dynmodel_move_joint(void *ctx, double t, double theta[4], double dtheta[4],
                   double ddtheta[4]);

#endif
