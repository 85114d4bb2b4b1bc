/* soak_gen.h -- the soak's seeded random operator commands (tests/soak/README.md): a
 * splitmix64 generator (one 64-bit seed replays a run exactly) and the commands an operator
 * gives at rest and while the robot moves, valid and invalid, weighted so the robot moves
 * most of the time. Pure: no runtime, no I/O. */
#ifndef SOAK_GEN_H
#define SOAK_GEN_H

#include <stdint.h>

#include "robot/robot_param.h"
#include "tasks/main/main1_interface.h"

typedef struct SoakRng { uint64_t s; } SoakRng;

uint64_t soak_rng_next(SoakRng *r);
double soak_u01(SoakRng *r);                       /* [0, 1) */
double soak_uniform(SoakRng *r, double a, double b);
int soak_chance(SoakRng *r, double p);             /* 1 with probability p */

/* The ranges the operator commands, from the thesis' reference moves (MODEL.md 9.6): a
 * move's acceleration up to 160 m/s^2 and its peak speed (1.875 d / tf of the quintic) no
 * more than the fastest reference move's (home -> (0.3, -0.8, 0) at 160 m/s^2: 5.7 m/s). */
#define SOAK_ACC_MIN 20.0         /* m/s^2 */
#define SOAK_ACC_MAX 160.0        /* m/s^2 */
#define SOAK_V_PEAK_MAX 5.7       /* m/s */
#define SOAK_WS_MARGIN 0.01       /* m: valid targets this far inside the cylinder */
#define SOAK_JOG_V_MIN 0.05       /* m/s: line jog speeds */
#define SOAK_JOG_V_MAX 1.0
#define SOAK_JOG_ACC_MIN 2.0      /* m/s^2 */
#define SOAK_JOG_ACC_MAX 20.0
#define SOAK_CIRCLE_R_MIN 0.02    /* m */
#define SOAK_CIRCLE_R_MAX 0.2
#define SOAK_CIRCLE_W_MIN 2.0     /* rad/s */
#define SOAK_CIRCLE_W_MAX 16.0    /* the MODEL.md circle's 16 rad/s */
#define SOAK_CIRCLE_A_MAX 800.0   /* rad/s^2: the MODEL.md circle's */
#define SOAK_CIRCLE_V_MAX 3.2     /* m/s: the MODEL.md circle's omega r */

/* What the operator does next. */
typedef enum SoakActKind {
    ACT_NONE = 0,     /* nothing this instant */
    ACT_COMMAND,      /* send cmd */
    ACT_PARAM,        /* write P as Main1.param_request, then PARAM_SET */
    ACT_IDLE          /* wait idle_cycles bus cycles */
} SoakActKind;

typedef struct SoakAction {
    SoakActKind kind;
    MainCommand cmd;
    int must_refuse;         /* Main1 must refuse it (its reply) */
    int ws_invalid;          /* a path that leaves the workspace: STATE_CHECK_WORKSPACE refuses it */
    RobotParameter P;        /* ACT_PARAM */
    int param_valid;         /* ACT_PARAM: robot_param_validate must accept P (else refuse) */
    uint32_t idle_cycles;    /* ACT_IDLE */
    double tf;               /* s: a move's duration (quintic, 5.1), 0 otherwise */
    const char *what;        /* a name for the log */
} SoakAction;

/* The safe stop the operator predicts Main1's check with (soak_stop.h): a_q [rad/s^2, motor
 * side] the drives' quickstop_decel, dt [s] the cycle the path is sampled at; a_q 0: none. */
typedef struct SoakStopRule { double a_q, dt; } SoakStopRule;

/* At rest (STATE_WAIT, motors on, no error): p = the set TCP now, P = the parameter set in
 * force (the workspace), base = the set the operator varies (the robot's true one). A move,
 * HOME or circle whose safe stop leaves the workspace (stop) is marked ws_invalid. */
SoakAction soak_gen_at_rest(SoakRng *r, const double p[3], const RobotParameter *P,
                            const RobotParameter *base, const SoakStopRule *stop);
/* While a motion runs (state: MainState; jog_circle: a circle jog): mostly nothing; at a
 * low rate a STOP, a new jog speed or a command that must be refused. */
SoakAction soak_gen_in_motion(SoakRng *r, int state, int jog_circle, int refuse_safe);

/* The quintic point-to-point move's duration (tasks/README.md, STATE_MOVING). */
double soak_move_tf(double d, double acc);

#endif
