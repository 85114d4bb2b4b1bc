/* path_workspace.h -- the thesis' STATE_CHECK_WORKSPACE: before a move starts, both end
 * points lie in the workspace cylinder and every point the drives would get (the path
 * sampled at the cycle time) is reachable within the arm limits. For Main1 and the CLI.
 *
 * Cyclic use: no allocation, no I/O, and the work of one call is bounded by its budget
 * (cost units, below), so a long move is checked over a few cycles: path_ws_begin() once, then path_ws_run(&c, budget) each cycle until it answers
 * something else than PATH_WS_PENDING. A failure names the point, its time and the arm.
 *
 * Which points: a point-to-point move runs on a straight line, and the cylinder is convex,
 * so its two end points suffice for the cylinder test; reachability within the arm limits
 * is not convex, so it is checked at every sampled point. A jog or a circle (any other
 * PathSegment) is checked at every sampled point up to its end time, cylinder and limits.
 *
 * Cost: the inverse kinematics of a point is ~3,100 instructions (x86-64, mostly libm's
 * atan2 / asin / sin / cos). The check decides most points without it (PathWsFast): the same
 * reachability test as kin_inverse (bit for bit the same K and rho), then each arm's angle
 * as a unit vector (sqrt only) against the limit interval with a margin; a point within the
 * margin of a limit, or near the reach, or near the elbow's branch switch, goes to
 * kin_inverse itself, so every answer is the inverse kinematics' answer.
 *
 * The safe stop (path_ws_begin_stop): a motion is accepted only if the safe stop from every
 * point of it ends inside the cylinder too. The stop is the bus master's common ramp
 * (twin/sync_stop.h): from the last set position theta and the set speed measured
 * over the last bus cycle w, every axis decelerates to 0 in the same T_s = max_i |w_i| G / a_q
 * (a_q the drives' quickstop_decel, motor side; G the gear) rounded up to whole cycles, and
 * ends at theta + w T_s / 2. The check takes FK there (exactly, kin_forward) against the
 * cylinder; the cylinder is convex, so the chord from the point to that end is inside and what
 * the TCP leaves it by is FK's bow along the ramp's joint segment (tests/soak/README.md,
 * finding 8). The 4th axis does not move the TCP and stands during moves and jogs. */
#ifndef PATH_WORKSPACE_H
#define PATH_WORKSPACE_H

#include "robot/kinematics.h"
#include "robot/path.h"
#include "robot/robot_param.h"

typedef enum PathWsStatus {
    PATH_WS_OK = 0,    /* every point passed */
    PATH_WS_PENDING,   /* the budget is used up: call path_ws_run again */
    PATH_WS_FAILED,    /* a point failed: PathWsCheck.fail says which and why */
    PATH_WS_BAD_INPUT  /* NULL pointer, a segment or cycle time the sampler refuses, or a
                          budget < 1: nothing checked */
} PathWsStatus;

typedef enum PathWsWhere {
    PATH_WS_NONE = 0,
    PATH_WS_START,     /* start point of a point-to-point move */
    PATH_WS_END,       /* end point of a point-to-point move */
    PATH_WS_SAMPLE,    /* a sampled point, at time t */
    PATH_WS_STOP       /* the safe stop from the sampled point at time t ends outside */
} PathWsWhere;

typedef struct PathWsFailure {
    PathWsWhere where;
    KinStatus reason;  /* KIN_OUTSIDE_WORKSPACE (the cylinder test), else the inverse
                          kinematics' status: UNREACHABLE, OUTSIDE_LIMITS, BAD_INPUT */
    int arm;           /* 1..3, the arm that failed; 0 for the cylinder test */
    double t;          /* s since the start of the path (start 0, end its end time) */
    double p[3];       /* m, the point, base frame */
    double p_stop[3];  /* m, PATH_WS_STOP: where the safe stop from p ends */
    double excess;     /* m, PATH_WS_STOP: how far that end lies outside (path_ws_excess) */
} PathWsFailure;

/* The constants of the fast test for one parameter set (path_ws_fast_init). */
typedef struct PathWsFast {
    const RobotParameter *P;
    int usable;               /* 0: every point goes to kin_inverse (limits outside [-pi, pi]) */
    double c[3], s[3];        /* cos, sin of arm i's angle, as kin_to_arm computes them */
    double L, cphi, sphi;     /* m, the elbow's lever and the angle its offset l4r makes */
    double cmid, smid, cwid;  /* cos, sin of the limits' mid angle, cos of their half width */
    long long ik_points;      /* points that needed kin_inverse (statistics, tests) */
} PathWsFast;

/* Cost units of one point in path_ws_run's budget: a point decided by the fast test costs 1,
 * one that needed kin_inverse PATH_WS_IK_UNITS (callgrind, x86-64 gcc -O2: ~560 instructions
 * a point with the sampler's step, ~3,700 with kin_inverse; tasks/README.md "Measured
 * costs"). */
#define PATH_WS_IK_UNITS 7
/* Cost units the safe-stop check adds to a point (its arm angles, the ramp, kin_forward at its
 * end: ~1,200 instructions, tasks/README.md "Measured costs"). */
#define PATH_WS_STOP_UNITS 2

typedef struct PathWsCheck {
    const RobotParameter *P;  /* must stay valid and unchanged until the check is done */
    PathWsFast fast;
    PathSampler smp;          /* the sampled points, a copy of the segment inside */
    int stage;                /* next: 0 start, 1 end, 2 samples; 3 done */
    double stop_decel;        /* rad/s^2, motor side: the safe stop's a_q; 0: not checked */
    double dt;                /* s: the cycle time (the bus cycle the speed is measured over) */
    double c_prev[3], s_prev[3]; /* cos, sin of the previous sample's arm angles (the speed) */
    PathWsStatus status;      /* the answer once done (OK or FAILED) */
    long long checked;        /* points checked so far */
    PathWsFailure fail;       /* where = PATH_WS_NONE unless status is FAILED */
} PathWsCheck;

const char *path_ws_status_str(PathWsStatus s);

/* Prepares the check of seg sampled at cycle time dt [s] against P's workspace and arm
 * limits; checks nothing yet. Returns PATH_WS_PENDING, or BAD_INPUT with *c untouched. */
PathWsStatus path_ws_begin(PathWsCheck *c, const RobotParameter *P, const PathSegment *seg,
                           double dt);

/* As path_ws_begin, and the safe stop from every sampled point ends inside the cylinder
 * (the header's comment): stop_decel [rad/s^2, motor side] the drives' quick-stop deceleration
 * (> 0), or 0 for no stop check. A point costs PATH_WS_STOP_UNITS more. */
PathWsStatus path_ws_begin_stop(PathWsCheck *c, const RobotParameter *P, const PathSegment *seg,
                                double dt, double stop_decel);

/* Checks points while the cost units spent in this call are below budget (a point costs 1,
 * or PATH_WS_IK_UNITS when it needed kin_inverse; so at most budget points, and at most
 * budget - 1 + PATH_WS_IK_UNITS units). Returns PENDING (call again), OK, FAILED (c->fail), or
 * BAD_INPUT (c NULL, not begun, or budget < 1). Once done, answers the same again. */
PathWsStatus path_ws_run(PathWsCheck *c, long long budget);

/* One point: in the cylinder when `cylinder` is nonzero, then reachable within the arm
 * limits. KIN_OK, or the failing status with *arm (0 for the cylinder test). */
KinStatus path_ws_point(const RobotParameter *P, const double p[3], int cylinder, int *arm);

/* The fast test's constants for P (P must stay valid and unchanged while f is used). */
void path_ws_fast_init(PathWsFast *f, const RobotParameter *P);
/* path_ws_point's answer (the same status and arm, always), cheaper: *ik is set to 1 when
 * the point needed kin_inverse, else 0 (ik may be NULL). */
KinStatus path_ws_point_fast(PathWsFast *f, const double p[3], int cylinder, int *arm, int *ik);

/* m outside the workspace cylinder, 0 inside: the radial plus the vertical excess. */
double path_ws_excess(const RobotParameter *P, const double p[3]);
/* path_ws_point_fast, and when it passes c, s = cos, sin of the arm angles at p (the fast
 * test's unit vectors, or kin_inverse's angles). */
KinStatus path_ws_point_fast_cs(PathWsFast *f, const double p[3], int cylinder, int *arm,
                               int *ik, double c[3], double s[3]);
/* cos, sin of the arm angles at p (kin_inverse_raw's angles, to rounding) without the limit
 * test: the fast test's unit vectors, kin_inverse_raw where it cannot decide (*ik = 1 then;
 * ik may be NULL). */
KinStatus path_ws_arm_cs(PathWsFast *f, const double p[3], double c[3], double s[3], int *ik);
/* Arm rates [rad/s] of plate velocity v [m/s] at the pose (arm angles' cos c, sin s; p) (the
 * inverse Jacobian, row by row from the closure |p - C_i(theta_i)| = l3; no inverse
 * kinematics). SINGULAR when an arm's row vanishes. */
KinStatus path_ws_arm_rates(const RobotParameter *P, const double c[3], const double s[3],
                            const double p[3], const double v[3], double dtheta[3]);
/* Where the safe stop from the arm angles theta (cos c, sin s) at arm rates dtheta [rad/s]
 * ends: T_s = max_i |dtheta_i| GearRatio / stop_decel rounded up to whole dt, p_end =
 * FK(theta + dtheta T_s / 2) (kin_forward_cs). KIN_OK, or kin_forward's status (the ramp's
 * end is no pose), BAD_INPUT (stop_decel, dt). */
KinStatus path_ws_stop_end(const RobotParameter *P, const double c[3], const double s[3],
                           const double dtheta[3], double stop_decel, double dt,
                           double p_end[3]);

#endif
