/* state_machine.c -- Main1's state machines of thesis chapter 7 (state_machine.h). */
#include "tasks/main/state_machine.h"

#include <math.h>
#include <string.h>

#include "tasks/error_text.h"

/* The texts are built without snprintf (tasks/error_text.h): a refusal with numbers costs
 * ~6,000 instructions through printf, in the class-#1 cycle. */
static void say(MainCore *c, const char *text)
{
    TextBuf t;
    text_init(&t, c->message, sizeof c->message);
    text_str(&t, text, sizeof c->message);
}

/* "(x, y, z)" with "%.3f" and sep between the numbers */
static void text_point(TextBuf *t, const double p[3], const char *sep)
{
    text_str(t, "(", 1);
    for (int k = 0; k < 3; k++) {
        if (k)
            text_str(t, sep, 2);
        text_fixed3(t, p[k]);
    }
    text_str(t, ")", 1);
}

/* A refusal of main_core_command: its code kept in c->reason beside the text returned. */
static const char *refuse(MainCore *c, MainReason code, const char *text)
{
    c->reason = code;
    return text;
}

static int finite3(const double v[3])
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

/* The set values of sample s; on a kinematics failure the old ones stay and the state
 * machine stops in STATE_ERROR (the workspace check makes this the exception). */
static int take_sample(MainCore *c, const PathSample *s)
{
    JointSet js;
    KinStatus st = setpoint_from_sample(&c->ws_fast, &c->arm_memo, s, c->js.theta[3], &js);
    if (st != KIN_OK) {
        char why[MAIN1_TEXT_MAX];
        TextBuf t;
        text_init(&t, why, sizeof why);
        text_str(&t, "set value: ", sizeof why);
        text_str(&t, kin_status_str(st), sizeof why);
        text_str(&t, " at ", 4);
        text_point(&t, s->p, ", ");
        text_str(&t, " m", 2);
        main_core_error(c, why);
        return -1;
    }
    c->smp = *s;
    c->js = js;
    return 0;
}

static void rest_at_sample(MainCore *c)
{
    for (int i = 0; i < 3; i++) {
        c->smp.v[i] = 0.0;
        c->smp.a[i] = 0.0;
        c->js.dtheta[i] = 0.0;
        c->js.ddtheta[i] = 0.0;
    }
    c->state = STATE_WAIT;
    c->jog = 0;
}

int main_core_set_params(MainCore *c, const RobotParameter *P)
{
    const double zero[3] = {0.0, 0.0, 0.0};
    double home[3];
    if (!P || setpoint_tcp(P, zero, home) != KIN_OK)
        return -1;
    c->P = P;
    path_ws_fast_init(&c->ws_fast, P);
    setpoint_memo_clear(&c->arm_memo);
    memcpy(c->home, home, sizeof home);
    return 0;
}

int main_core_init(MainCore *c, const RobotParameter *P, double T)
{
    memset(c, 0, sizeof *c);
    c->T = T;
    c->state = STATE_WAIT;
    if (!(T > 0.0) || main_core_set_params(c, P) != 0)
        return -1;
    const double zero[4] = {0.0, 0.0, 0.0, 0.0};
    return main_core_take_actual(c, zero);
}

int main_core_take_actual(MainCore *c, const double theta[4])
{
    double p[3];
    if (setpoint_tcp(c->P, theta, p) != KIN_OK)
        return -1;
    memset(&c->smp, 0, sizeof c->smp);
    memcpy(c->smp.p, p, sizeof p);
    setpoint_at_rest(theta, &c->js);
    return 0;
}

int main_core_at_rest(const MainCore *c)
{
    return c->state == STATE_WAIT || c->state == STATE_ERROR;
}

int main_core_at_home(const MainCore *c)
{
    for (int i = 0; i < 3; i++)   /* 1e-9 m: a move to home ends exactly at p1 */
        if (fabs(c->smp.p[i] - c->home[i]) > 1e-9)
            return 0;
    return main_core_at_rest(c);
}

/* The model choice of 7.2 compares this with switchspeed. The thesis takes the desired jog
 * speed; a stop's desired speed is 0, which would hand the whole braking ramp (robot still
 * fast) to dynamic model 2 at 62.4 ms. So: the larger of the target speed and the speed of
 * the jog at its last sample, and model 1 carries a ramp down until it is below switchspeed. */
double main_core_jog_speed(const MainCore *c)
{
    const PathVelocityChange *vc;
    PathScalar now;
    double v = fabs(c->jog_vf);
    if (c->state != STATE_REF_CHANGE && c->state != STATE_JOGGING)
        return 0.0;
    if (c->seg.kind == PATH_KIND_LINE_JOG)
        vc = &c->seg.u.line.vc;
    else if (c->seg.kind == PATH_KIND_CIRCLE_JOG)
        vc = &c->seg.u.circle.vc;
    else
        return v;
    if (path_velocity_change_eval(vc, c->t, &now) == PATH_OK && fabs(now.v) > v)
        v = fabs(now.v);
    return v;
}

/* --- commands ---------------------------------------------------------------------- */

static const char *start_move(MainCore *c, const double target[3], double acc)
{
    if (!finite3(target))
        return refuse(c, REASON_BAD_ARGUMENT, "move: target not finite");
    if (!(acc > 0.0) || !isfinite(acc))
        return refuse(c, REASON_BAD_ARGUMENT, "move: acc must be finite and > 0 m/s^2");
    PathSegment seg;
    seg.kind = PATH_KIND_PTP;
    if (path_ptp_init(&seg.u.ptp, c->smp.p, target, acc) != PATH_OK)
        return refuse(c, REASON_PATH, "move: path refused (target too close for this acc)");
    if (path_ws_begin_stop(&c->ws, c->P, &seg, c->T, c->stop_decel) != PATH_WS_PENDING)
        return refuse(c, REASON_PATH, "move: the path cannot be sampled at the cycle time");
    c->seg = seg;
    c->move_acc = acc;
    c->jog = 0;
    c->state = STATE_CHECK_WORKSPACE;
    return NULL;
}

/* Where the safe stop from path sample s ends (robot/path_workspace.h: the bus master's common
 * ramp at the drives' quickstop_decel), the speed from the sample's velocity through the
 * inverse Jacobian. KIN_OK, OUTSIDE_WORKSPACE with *excess [m], or the kinematics' status. */
static KinStatus safe_stop_end_cs(MainCore *c, const double cs[3], const double sn[3],
                                  const double p[3], const double v[3], double p_end[3],
                                  double *excess)
{
    double w[3];
    KinStatus st = path_ws_arm_rates(c->P, cs, sn, p, v, w);
    *excess = 0.0;
    if (st == KIN_OK)
        st = path_ws_stop_end(c->P, cs, sn, w, c->stop_decel, c->T, p_end);
    if (st == KIN_OK && (st = kin_workspace_check(c->P, p_end)) == KIN_OUTSIDE_WORKSPACE)
        *excess = path_ws_excess(c->P, p_end);
    return st;
}

static KinStatus safe_stop_end(MainCore *c, const double p[3], const double v[3],
                               double p_end[3], double *excess)
{
    double cs[3], sn[3];
    KinStatus st = setpoint_arm_cs(&c->ws_fast, &c->arm_memo, p, cs, sn);
    *excess = 0.0;
    return st == KIN_OK ? safe_stop_end_cs(c, cs, sn, p, v, p_end, excess) : st;
}

static const char *start_line(MainCore *c, const MainCommand *cmd)
{
    PathSegment seg;
    seg.kind = PATH_KIND_LINE_JOG;
    if (!isfinite(cmd->speed) || !(cmd->acc > 0.0) || !isfinite(cmd->acc))
        return refuse(c, REASON_BAD_ARGUMENT, "jog: speed must be finite, acc finite and > 0");
    PathStatus st = path_line_jog_init(&seg.u.line, c->smp.p, cmd->dir, 0.0, cmd->speed,
                                       cmd->acc, (PathProfile)cmd->profile);
    if (st != PATH_OK)
        return refuse(c, REASON_BAD_ARGUMENT,
                      st == PATH_BAD_DIRECTION ? "jog: direction of zero length"
                      : st == PATH_BAD_PROFILE ? "jog: profile must be 0 (cubic) or 1 (quintic)"
                                               : "jog: bad input");
    c->seg = seg;
    c->t = 0.0;
    c->jog = 1;
    c->jog_vf = cmd->speed;
    c->jog_acc = cmd->acc;
    c->profile = (PathProfile)cmd->profile;
    c->stop_scheduled = 0;   /* an earlier jog's border stop: this one is checked afresh */
    c->change_line_ok = 0;   /* an earlier jog's planned change is not this one's */
    c->jog_from_outside = path_ws_excess(c->P, c->smp.p) > 0.0;
    c->state = STATE_REF_CHANGE;   /* 7.2: the path is made in STATE_REF_CHANGE */
    c->change_t = 0.0;
    c->change_vf = cmd->speed;
    c->change_acc = cmd->acc;
    return NULL;
}

static const char *start_circle(MainCore *c, const MainCommand *cmd)
{
    double dx = c->smp.p[0] - cmd->centre[0], dz = c->smp.p[2] - cmd->centre[2];
    double r = sqrt(dx * dx + dz * dz);
    if (!finite3(cmd->centre) || !isfinite(cmd->speed) || !(cmd->acc > 0.0) ||
        !isfinite(cmd->acc))
        return refuse(c, REASON_BAD_ARGUMENT, "circle: centre and speed must be finite, acc finite and > 0");
    if (!(r > 1e-4))
        return refuse(c, REASON_PATH, "circle: the plate lies on the centre (radius < 0.1 mm)");
    double centre[3] = {cmd->centre[0], c->smp.p[1], cmd->centre[2]};
    PathSegment seg;
    seg.kind = PATH_KIND_CIRCLE_JOG;
    /* phi from the z-axis towards x (path.h): p = c + r (sin phi, 0, cos phi) */
    PathStatus st = path_circle_jog_init(&seg.u.circle, centre, r, atan2(dx, dz), 0.0,
                                         cmd->speed, cmd->acc, (PathProfile)cmd->profile);
    if (st != PATH_OK)
        return refuse(c, REASON_BAD_ARGUMENT,
                      st == PATH_BAD_PROFILE ? "circle: profile must be 0 (cubic) or 1 (quintic)"
                                             : "circle: bad input");
    c->seg = seg;
    c->t = 0.0;
    c->jog = 2;
    c->jog_vf = cmd->speed;
    c->jog_acc = cmd->acc;
    c->profile = (PathProfile)cmd->profile;
    c->ws_circle_next = 0;
    c->circle_w_checked = fabs(cmd->speed);
    c->phi_base = 0.0;
    c->phi_done = 0.0;
    c->stop_scheduled = 0;
    c->change_t = 0.0;
    c->change_vf = cmd->speed;
    c->change_acc = cmd->acc;
    c->state = STATE_CHECK_WORKSPACE;   /* the whole circle before any axis moves */
    return NULL;
}

static int line_stop_ok(MainCore *c, const PathLineJog *j, double ts, double acc);

static const char *speed_change(MainCore *c, double vf, double acc)
{
    if (!isfinite(vf) || !(acc > 0.0) || !isfinite(acc))
        return refuse(c, REASON_BAD_ARGUMENT, "jog speed: speed must be finite, acc finite and > 0");
    /* the circle's safe stops were checked at its speed (check_circle): not a faster one */
    if (c->jog == 2 && fabs(vf) > c->circle_w_checked)
        return refuse(c, REASON_WORKSPACE, "jog speed: faster than the circle's checked safe stops: stop, start anew");
    if (c->jog == 1 && vf != 0.0 && c->state == STATE_JOGGING) {
        /* the border check stops the jog one sample after the change at the earliest, with
         * the new acceleration: a softer one may need more room than is left */
        PathLineJog j = c->seg.u.line;
        c->change_line_ok = 0;
        if (path_line_jog_change(&j, c->t + c->T, vf, acc) != PATH_OK ||
            !line_stop_ok(c, &j, c->T, acc))
            return refuse(c, REASON_WORKSPACE,
                          c->stop_safe_out
                              ? "jog speed: the safe stop at this speed would leave the workspace"
                              : "jog speed: its stop at this acc would leave the workspace");
        c->change_line = j;   /* ref_change's own path_line_jog_change: the same inputs */
        c->change_line_t = c->t + c->T;
        c->change_line_ok = 1;
    }
    c->change_t = c->t + c->T;
    c->change_vf = vf;
    c->change_acc = acc;
    c->jog_vf = vf;
    c->jog_acc = acc;
    c->state = STATE_REF_CHANGE;
    return NULL;
}

/* A stop of a move: along its line with the move's acceleration, unless the move itself
 * comes to rest sooner (then it simply ends). */
static const char *stop_move(MainCore *c)
{
    const PathPtp *m = &c->seg.u.ptp;
    double v = 0.0, left = 0.0;
    for (int i = 0; i < 3; i++) {
        v += c->smp.v[i] * m->e[i] / m->d;
        left += (m->p1[i] - c->smp.p[i]) * m->e[i] / m->d;
    }
    PathSegment seg;
    seg.kind = PATH_KIND_LINE_JOG;
    if (path_line_jog_init(&seg.u.line, c->smp.p, m->e, v, 0.0, c->move_acc,
                           PATH_PROFILE_CUBIC) != PATH_OK)
        return NULL;   /* v = 0 already: the move ends at rest */
    if (path_velocity_change_distance(&seg.u.line.vc) >= left)
        return NULL;   /* the move stops at its target first */
    c->seg = seg;
    c->t = 0.0;
    c->state = STATE_STOPPING;
    return NULL;
}

static const char *busy_reason(const MainCore *c)
{
    static char buf[MAIN1_TEXT_MAX];
    TextBuf t;
    text_init(&t, buf, sizeof buf);
    text_str(&t, "busy in ", sizeof buf);
    text_str(&t, main_state_name(c->state), sizeof buf);
    text_str(&t, ": stop first", sizeof buf);
    return buf;
}

const char *main_core_command(MainCore *c, const MainCommand *cmd)
{
    c->reason = REASON_NONE;
    switch (cmd->code) {
    case CMD_RESET:
        c->refused = 0;
        c->message[0] = '\0';
        c->message_code = REASON_NONE;
        return NULL;
    case CMD_STOP:
        if (c->state == STATE_CHECK_WORKSPACE) {
            c->state = STATE_WAIT;
            c->jog = 0;
        } else if (c->state == STATE_MOVING) {
            return stop_move(c);
        } else if (c->state == STATE_JOGGING || c->state == STATE_REF_CHANGE) {
            /* stopping already (a STOP, the border, the full turn): that ramp goes on, a
             * new one from its speed now would start at zero deceleration and end later */
            if (c->jog_vf == 0.0)
                return NULL;
            return speed_change(c, 0.0, c->jog_acc);
        }
        return NULL;
    case CMD_JOG_SPEED:
        if (c->state != STATE_JOGGING)
            return refuse(c, REASON_NOT_JOGGING, "jog speed: not jogging");
        if (c->jog == 2 && c->stop_scheduled)
            return refuse(c, REASON_NOT_JOGGING, "jog speed: the circle is stopping after its full turn");
        if (c->stop_scheduled)
            return refuse(c, REASON_NOT_JOGGING, "jog speed: the jog is stopping at the workspace border");
        return speed_change(c, cmd->speed, cmd->acc);
    case CMD_MOVE:
    case CMD_HOME:
    case CMD_JOG_LINE:
    case CMD_JOG_CIRCLE:
        if (c->state != STATE_WAIT)
            return refuse(c, REASON_BUSY, busy_reason(c));
        if (c->refused)
            return refuse(c, REASON_RESET_FIRST, "the last path left the workspace: reset first");
        if (cmd->code == CMD_MOVE)
            return start_move(c, cmd->target, cmd->acc);
        if (cmd->code == CMD_HOME)
            return start_move(c, c->home, cmd->acc);
        return cmd->code == CMD_JOG_LINE ? start_line(c, cmd) : start_circle(c, cmd);
    default:
        return refuse(c, REASON_UNKNOWN_COMMAND, "unknown command");
    }
}

/* --- one cycle --------------------------------------------------------------------- */

static void refuse_path(MainCore *c, const PathWsFailure *f)
{
    TextBuf t;
    text_init(&t, c->message, sizeof c->message);
    if (f->where == PATH_WS_STOP) {
        text_str(&t, "safe stop from ", sizeof c->message);
        text_point(&t, f->p, ",");
        text_str(&t, " t=", 3);
        text_fixed3(&t, f->t);
        if (f->reason == KIN_OUTSIDE_WORKSPACE) {
            text_str(&t, " s ends ", sizeof c->message);
            text_fixed1(&t, f->excess * 1e3);
            text_str(&t, " mm outside: reset", sizeof c->message);
        } else {
            text_str(&t, " s: its end ", sizeof c->message);
            text_str(&t, kin_status_str(f->reason), sizeof c->message);
            text_str(&t, ": reset", sizeof c->message);
        }
    } else {
        text_str(&t, "path outside the workspace at ", sizeof c->message);
        text_point(&t, f->p, ", ");
        text_str(&t, " m: ", 4);
        text_str(&t, kin_status_str(f->reason), sizeof c->message);
        if (f->arm)
            text_str(&t, " (arm)", 6);
        text_str(&t, ": reset", sizeof c->message);
    }
    c->refused = 1;
    c->message_code = REASON_WORKSPACE;
    c->state = STATE_WAIT;
    c->jog = 0;
}

/* The circle's check: its MAIN_CIRCLE_POINTS points (the cylinder, the arm limits) and the
 * safe stop from each at the circle's speed (its ramps are slower: a shorter stop on the same
 * joint-space ray; the failure's t: the time at that speed from the start angle). */
static void check_circle(MainCore *c)
{
    const PathCircleJog *j = &c->seg.u.circle;
    /* the budget in path_ws_run's units: a point 1, one that needed kin_inverse more */
    for (int units = 0; units < MAIN_WS_BUDGET && c->ws_circle_next < MAIN_CIRCLE_POINTS;) {
        double phi = j->phi0 + MAIN_TWO_PI * c->ws_circle_next / MAIN_CIRCLE_POINTS;
        PathWsFailure f = {PATH_WS_SAMPLE, KIN_OK, 0, 0.0,
                           {j->c[0] + j->r * sin(phi), j->c[1], j->c[2] + j->r * cos(phi)},
                           {0.0, 0.0, 0.0}, 0.0};
        double cs[3], sn[3], w = j->vc.vf;
        int ik;
        f.reason = path_ws_point_fast_cs(&c->ws_fast, f.p, 1, &f.arm, &ik, cs, sn);
        units += ik ? PATH_WS_IK_UNITS : 1;
        if (f.reason == KIN_OK && c->stop_decel > 0.0) {
            double v[3] = {w * j->r * cos(phi), 0.0, -w * j->r * sin(phi)};
            units += PATH_WS_STOP_UNITS;
            f.reason = safe_stop_end_cs(c, cs, sn, f.p, v, f.p_stop, &f.excess);
            f.where = PATH_WS_STOP;
            f.t = w != 0.0 ? (phi - j->phi0) / fabs(w) : 0.0;
        }
        if (f.reason != KIN_OK) {
            refuse_path(c, &f);
            return;
        }
        c->ws_circle_next++;
    }
    if (c->ws_circle_next == MAIN_CIRCLE_POINTS)
        c->state = STATE_REF_CHANGE;
}

static void check_workspace(MainCore *c)
{
    if (c->jog == 2) {
        check_circle(c);
        return;
    }
    PathWsStatus st = path_ws_run(&c->ws, MAIN_WS_BUDGET);
    if (st == PATH_WS_PENDING)
        return;
    if (st != PATH_WS_OK) {
        refuse_path(c, &c->ws.fail);
        return;
    }
    c->t = 0.0;   /* the first set value goes out next cycle, at t = T */
    c->state = STATE_MOVING;
}

static void step_moving(MainCore *c)
{
    PathSample s;
    double tf = c->seg.u.ptp.tf;
    double t = c->t + c->T;
    if (t > tf - 1e-9 * c->T)   /* the last sample exactly at tf (path_sampler's merge) */
        t = tf;
    if (path_eval(&c->seg, t, &s) != PATH_OK || take_sample(c, &s) != 0)
        return;
    c->t = t;
    if (t >= tf)
        rest_at_sample(c);
}

/* Angle travelled around the circle at time t of the circle in force. */
static double circle_angle(const MainCore *c, double t)
{
    PathScalar ps;
    if (path_circle_jog_polar(&c->seg.u.circle, t, &ps) != PATH_OK)
        return c->phi_done;
    return c->phi_base + (ps.s - c->seg.u.circle.phi0);
}

static int jog_sample(MainCore *c, double t)
{
    PathSample s;
    if (path_eval(&c->seg, t, &s) != PATH_OK) {
        main_core_error(c, "jog: the path cannot be evaluated");
        return -1;
    }
    if (take_sample(c, &s) != 0)
        return -1;
    c->t = t;
    if (c->jog == 2)
        c->phi_done = circle_angle(c, t);
    return 0;
}

static void line_border(MainCore *c);

/* Whether speed_change planned the change in force (change_t, change_vf, change_acc) on
 * the path in force: it did it on a copy with those inputs, so the result is the same bits
 * as planning it again (~420 instructions). Taken once. */
static int line_change_planned(MainCore *c)
{
    const PathLineJog *j = &c->change_line;
    int ok = c->change_line_ok && j->vc.vf == c->change_vf && j->vc.acc == c->change_acc &&
             c->change_line_t == c->change_t;
    c->change_line_ok = 0;
    return ok;
}

/* STATE_REF_CHANGE (7.2): the path of the new speed from the jog's state at change_t (a
 * time within this cycle), then this cycle's sample on it; a jog from rest starts here. */
static void ref_change(MainCore *c)
{
    double t_next = c->t + c->T;
    if (c->change_t > 0.0) {
        double tc = c->change_t;
        if (c->jog == 2)
            c->phi_base = circle_angle(c, tc);
        PathStatus st;
        if (c->jog == 1 && line_change_planned(c)) {
            c->seg.u.line = c->change_line;
            st = PATH_OK;
        } else {
            st = c->jog == 1
                     ? path_line_jog_change(&c->seg.u.line, tc, c->change_vf, c->change_acc)
                     : path_circle_jog_change(&c->seg.u.circle, tc, c->change_vf,
                                              c->change_acc);
        }
        if (st != PATH_OK) {
            main_core_error(c, "jog: speed change refused by the path");
            return;
        }
        t_next -= tc;
        c->change_t = 0.0;
    }
    if (jog_sample(c, t_next) != 0)
        return;
    c->state = STATE_JOGGING;
    if (c->jog == 1)
        line_border(c);   /* a new speed: its stop from the next sample on is checked now */
}

static double stop_distance(double v, double acc, PathProfile profile)
{
    PathVelocityChange vc;
    if (path_velocity_change_init(&vc, fabs(v), 0.0, acc, profile) != PATH_OK)
        return 0.0;
    return path_velocity_change_distance(&vc);
}

static void schedule_stop(MainCore *c, double tc, const char *why)
{
    c->change_t = tc;
    c->change_vf = 0.0;
    c->change_acc = c->jog_acc;
    c->jog_vf = 0.0;
    c->stop_scheduled = 1;
    c->state = STATE_REF_CHANGE;
    if (why) {
        say(c, why);
        c->message_code = REASON_WORKSPACE;
    }
}

/* The circle stops after one full turn: the stop starts at the time t* that makes it end
 * at 2 pi (at constant speed, where the angle is linear in t), within the next cycle. */
static void circle_turn(MainCore *c)
{
    const PathVelocityChange *vc = &c->seg.u.circle.vc;
    double w = fabs(vc->vf);
    if (c->stop_scheduled || w == 0.0)
        return;
    double d = stop_distance(w, c->jog_acc, c->profile);
    double left = MAIN_TWO_PI - fabs(c->phi_done);
    if (left - w * c->T > d)
        return;
    double ts = c->t + c->T;   /* not at constant speed yet: stop at the next sample */
    if (c->t >= vc->tf && left >= d)
        ts = c->t + (left - d) / w;
    schedule_stop(c, ts > c->t ? ts : c->t + c->T, NULL);
}

/* A line jog stops before its stopping point would leave the workspace. The earliest stop
 * begins at the next sample, t + T (schedule_stop, taken in STATE_REF_CHANGE), from the
 * speed the jog has then (a ramp in progress keeps changing it; path_line_jog_change keeps
 * speed, not acceleration). Each cycle checks where a stop beginning one sample later, at
 * t + 2T, would end; if outside, the stop begins at t + T, whose end the previous cycle
 * found inside (or, after a speed change, speed_change did): the stop ends at or before the
 * border. */
/* The safe stop from the jog's stop ramp (jog stop, from its time 0): at speed v the ramp's
 * displacement is about D (v / v0)^2 (T_s is proportional to v; D the displacement from the
 * ramp's start at v0), so along the line its end runs at f = s(tau) + |D| q(tau)^2 with
 * q = v / v0, and df/dtau = q (v0 T_r + 2 |D| q'): it grows while the ramp still brakes softly
 * (q' of the cubic -6 tau (1 - tau), of the quintic -30 tau^2 (1 - tau)^2), is largest where
 * tau (1 - tau) = m (cubic m = T_r v0 / (12 |D|), quintic m = sqrt(T_r v0 / (60 |D|))) when
 * m < 1/4, then falls and rises to the ramp's own end. So besides the ramp's start and its end
 * the one point to check is that maximum (plus half a cycle of travel for T_s's rounding up);
 * the remainder is FK's second-order change of D along the ramp. p: the point checked. */
static int ramp_safe_stops_inside(MainCore *c, const PathLineJog *stop, const double D[3],
                                  double p[3])
{
    double dn = sqrt(D[0] * D[0] + D[1] * D[1] + D[2] * D[2]), v0 = fabs(stop->vc.vs);
    double tr = stop->vc.tf;
    if (!(dn > 0.0) || !(v0 > 0.0) || !(tr > 0.0))
        return 1;
    double m = stop->vc.profile == PATH_PROFILE_QUINTIC ? sqrt(tr * v0 / (60.0 * dn))
                                                        : tr * v0 / (12.0 * dn);
    if (!(m < 0.25))
        return 1;   /* the end runs back from the start at once: the start decides */
    PathSample s;
    if (path_line_jog_eval(stop, 0.5 * (1.0 - sqrt(1.0 - 4.0 * m)) * tr, &s) != PATH_OK)
        return 0;
    double v = fabs(s.v[0] * stop->u[0] + s.v[1] * stop->u[1] + s.v[2] * stop->u[2]), q = v / v0;
    for (int k = 0; k < 3; k++)
        p[k] = s.p[k] + D[k] * q * q + (s.v[k] >= 0 ? 0.5 : -0.5) * fabs(s.v[k]) * c->T;
    return kin_workspace_check(c->P, p) == KIN_OK;
}

/* Whether a stop of line jog j beginning at its time ts, at acc, ends inside, and the safe
 * stops from j's sample at ts and along that stop's ramp too (robot/path_workspace.h,
 * ramp_safe_stops_inside); p: where the first outside one ends. */
static int line_stop_inside(MainCore *c, const PathLineJog *j, double ts, double acc,
                            double p[3])
{
    PathLineJog stop = *j;
    c->stop_safe_out = 0;
    if (path_line_jog_change(&stop, ts, 0.0, acc) != PATH_OK) {
        memcpy(p, j->p0, 3 * sizeof p[0]);
        return 0;
    }
    c->stop_safe_out = 1;   /* until the safe stops passed */
    if (c->stop_decel > 0.0) {
        /* the stop's sample at its time 0 without path_line_jog_eval: s = 0 there, so the
         * position is p0 and the velocity u vs (the same bits; ~220 instructions less) */
        double ex, D[3], sp[3], sv[3];
        for (int k = 0; k < 3; k++) {
            sp[k] = stop.p0[k];
            sv[k] = stop.u[k] * stop.vc.vs;
        }
        if (safe_stop_end(c, sp, sv, p, &ex) != KIN_OK)
            return 0;
        for (int k = 0; k < 3; k++)
            D[k] = p[k] - sp[k];
        if (!ramp_safe_stops_inside(c, &stop, D, p))
            return 0;
    }
    c->stop_safe_out = 0;
    double d = path_velocity_change_distance(&stop.vc);   /* signed along u */
    for (int k = 0; k < 3; k++)
        p[k] = stop.p0[k] + d * stop.u[k];
    int arm;
    return path_ws_point_fast(&c->ws_fast, p, 1, &arm, NULL) == KIN_OK;
}

/* A line jog that began outside the workspace (after a safe stop's per-axis ramps, say) may
 * run while its stopping point comes closer to the cylinder than its start was: the way back
 * in. Once a stopping point is inside, the border rule holds as for any jog. */
static int line_stop_ok(MainCore *c, const PathLineJog *j, double ts, double acc)
{
    double p[3];
    if (line_stop_inside(c, j, ts, acc, p)) {
        c->jog_from_outside = 0;
        return 1;
    }
    return c->jog_from_outside && path_ws_excess(c->P, p) < path_ws_excess(c->P, j->p0);
}

static void line_border(MainCore *c)
{
    if (c->stop_scheduled || c->jog_vf == 0.0)
        return;   /* stopping already */
    /* the time as the samples reach it, (t + T) + T: the same bits, so the set value two
     * cycles later finds the check's arm angles in arm_memo */
    if (!line_stop_ok(c, &c->seg.u.line, (c->t + c->T) + c->T, c->jog_acc))
        schedule_stop(c, c->t + c->T, "jog stopped at the workspace border");
}

static void step_jogging(MainCore *c)
{
    if (jog_sample(c, c->t + c->T) != 0)
        return;
    double tf;
    if (c->jog_vf == 0.0 && path_end_time(&c->seg, &tf) == PATH_OK && c->t >= tf) {
        rest_at_sample(c);   /* 7.2: the robot has stopped */
        return;
    }
    if (c->jog == 2)
        circle_turn(c);
    else
        line_border(c);
}

static void step_stopping(MainCore *c)
{
    double tf;
    if (path_end_time(&c->seg, &tf) != PATH_OK)
        tf = 0.0;
    double t = c->t + c->T;
    if (t > tf)
        t = tf;
    PathSample s;
    if (path_eval(&c->seg, t, &s) != PATH_OK || take_sample(c, &s) != 0)
        return;
    c->t = t;
    if (t >= tf)
        rest_at_sample(c);
}

void main_core_step(MainCore *c)
{
    switch (c->state) {
    case STATE_CHECK_WORKSPACE:
        check_workspace(c);
        break;
    case STATE_MOVING:
        step_moving(c);
        break;
    case STATE_REF_CHANGE:
        ref_change(c);
        break;
    case STATE_JOGGING:
        step_jogging(c);
        break;
    case STATE_STOPPING:
        step_stopping(c);
        break;
    case STATE_WAIT:
    case STATE_ERROR:
    default:
        break;
    }
}

void main_core_error(MainCore *c, const char *why)
{
    if (why) {
        say(c, why);
        c->message_code = REASON_ERROR;
    }
    c->state = STATE_ERROR;
    c->jog = 0;
    c->stop_scheduled = 0;
}

void main_core_reset_error(MainCore *c, const double theta_act[4])
{
    if (c->state != STATE_ERROR)
        return;
    if (main_core_take_actual(c, theta_act) == 0) {
        c->state = STATE_WAIT;
        c->message[0] = '\0';
        c->message_code = REASON_NONE;
    }
}
