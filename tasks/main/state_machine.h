/* state_machine.h -- Main1's two state machines of thesis chapter 7 on one state: move to
 * position (STATE_WAIT -> STATE_CHECK_WORKSPACE -> STATE_MOVING -> STATE_WAIT; homing is a
 * move to the home pose) and jogging along a line or around a circle (STATE_WAIT ->
 * STATE_REF_CHANGE -> STATE_JOGGING, speed changes and the stop through STATE_REF_CHANGE,
 * the circle stopping after one full turn). One call per class-#1 cycle, bounded work: the
 * workspace check runs a budget of points per cycle, nothing allocates. */
#ifndef STATE_MACHINE_H
#define STATE_MACHINE_H

#include "robot/path.h"
#include "robot/path_workspace.h"
#include "tasks/main/main1_interface.h"
#include "tasks/main/setpoint.h"

/* STATE_CHECK_WORKSPACE's budget a cycle in path_ws_run's cost units (path_workspace.h: a
 * point 1, ~560 instructions; a point that needs kin_inverse 7). From the measured class-#1
 * cycle (tasks/README.md, Measured costs): the rest of a check cycle is ~5,400 instructions
 * (Main1 at rest ~2,700, Axis_00..03 ~2,200, ErrorHandling ~500), so the check may take
 * 9,600 of the 15,000 of issue 9: 11 units a cycle, worst (11 - 1 + 7) x 560 = 9,500. That is
 * 11 points a cycle, 4.4 ms of check per 100 ms of path sampled at 0.4 ms. */
#define MAIN_WS_BUDGET 11
#define MAIN_CIRCLE_POINTS 360   /* points of a circle's workspace check (1 degree apart) */
#define MAIN_TWO_PI 6.283185307179586

typedef struct MainCore {
    const RobotParameter *P;
    double T;                 /* s: cycle time */
    MainState state;
    int refused;              /* a workspace refusal waits for a reset */
    char message[MAIN1_TEXT_MAX];
    MainReason message_code;  /* what message says (main1_reason.h) */
    MainReason reason;        /* the code of main_core_command's last refusal */
    /* the path in force */
    PathSegment seg;
    double t;                 /* s: time on seg of the last sample */
    PathWsCheck ws;           /* STATE_CHECK_WORKSPACE of a move */
    PathWsFast ws_fast;       /* the point test of P (circle check, a line jog's border) */
    ArmCsMemo arm_memo;       /* the border check's arm angles for the set values after it */
    int ws_circle_next;       /* circle check: next point, MAIN_CIRCLE_POINTS when done */
    double stop_decel;        /* rad/s^2 motor: the bus master's safe stop decelerates with the
                               * drives' quickstop_decel (Main1 reads it from them): every path
                               * point's safe stop must end inside (robot/path_workspace.h);
                               * 0 (at init): no safe stop is checked */
    double circle_w_checked;  /* rad/s: the circle speed whose safe stops were checked */
    int jog;                  /* 1 line, 2 circle (the jog pending or in force) */
    double jog_vf, jog_acc;   /* target speed and acceleration of the jog in force */
    double change_t;          /* STATE_REF_CHANGE: time on the old path where it changes */
    double change_vf, change_acc;
    /* a line jog's speed change as speed_change planned it (to check its stop): ref_change
     * takes it instead of planning it again when change_t, change_vf, change_acc match */
    PathLineJog change_line;
    double change_line_t;     /* s: the change_t it was planned at */
    int change_line_ok;
    int stop_scheduled;       /* Main1's own stop (circle: full turn; line: border) is on its way */
    int jog_from_outside;     /* a line jog that began outside the workspace, not yet back in */
    int stop_safe_out;        /* the last line-jog stop check failed on the safe stop */
    double phi_base;          /* rad: angle travelled before the last circle change */
    double phi_done;          /* rad: angle travelled since the circle started */
    PathProfile profile;
    double move_acc;          /* m/s^2 of the move in force (its stop uses it) */
    /* set values of the last sample */
    PathSample smp;
    JointSet js;
    double home[3];           /* m: the home pose, FK of theta = 0 */
} MainCore;

/* P must stay valid; a new set is applied only in STATE_WAIT (main_core_set_params). */
int main_core_init(MainCore *c, const RobotParameter *P, double T);
int main_core_set_params(MainCore *c, const RobotParameter *P);
/* The set pose from actual arm angles (motors on, after an error): no jump. 0 or -1. */
int main_core_take_actual(MainCore *c, const double theta[4]);
/* A motion command (MOVE, HOME, JOG_LINE, JOG_CIRCLE, JOG_SPEED, STOP, RESET): NULL when
 * accepted, else the reason (nothing changes), its code in c->reason. */
const char *main_core_command(MainCore *c, const MainCommand *cmd);
/* One cycle: advances the state and the set values. */
void main_core_step(MainCore *c);
/* ErrorHandling stops the axes: STATE_ERROR until main_core_reset_error. */
void main_core_error(MainCore *c, const char *why);
void main_core_reset_error(MainCore *c, const double theta_act[4]);
int main_core_at_rest(const MainCore *c);
/* The set pose is the home pose, at rest: the 7.1 table's "at home" and Initial's home
 * request, which belong to the set values. Not the robot's: Main1.status.at_home (Main1.c)
 * is from the axes' actual positions, which follow the set values D cycles late. */
int main_core_at_home(const MainCore *c);
/* The jog's speed for the model choice: the larger of |target speed| and |speed now|
 * (m/s, a circle rad/s; 0 when not jogging). */
double main_core_jog_speed(const MainCore *c);

#endif
