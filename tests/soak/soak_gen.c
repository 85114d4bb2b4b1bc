/* soak_gen.c -- the soak operator's random commands: splitmix64 (Steele, Lea, Flood 2014;
 * one 64-bit state, so a seed replays a run exactly) and the weighted choice of what to do at
 * rest and in motion. Every range is a named constant of soak_gen.h, derived from MODEL.md. */
#include "tests/soak/soak_gen.h"

#include <math.h>

#include "robot/kinematics.h"
#include "tests/soak/soak_stop.h"

#define TWO_PI 6.283185307179586

uint64_t soak_rng_next(SoakRng *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double soak_u01(SoakRng *r)
{
    return (double)(soak_rng_next(r) >> 11) * 0x1.0p-53;
}

double soak_uniform(SoakRng *r, double a, double b)
{
    return a + (b - a) * soak_u01(r);
}

int soak_chance(SoakRng *r, double p)
{
    return soak_u01(r) < p;
}

/* Index i with probability w[i] / sum(w). */
static int pick(SoakRng *r, const double *w, int n)
{
    double sum = 0.0;
    for (int i = 0; i < n; i++)
        sum += w[i];
    double u = soak_u01(r) * sum;
    for (int i = 0; i < n; i++) {
        if (u < w[i])
            return i;
        u -= w[i];
    }
    return n - 1;
}

double soak_move_tf(double d, double acc)
{
    return sqrt(10.0 * d * sqrt(3.0) / (3.0 * acc));
}

/* A point inside the cylinder, margin m from its wall (uniform over its volume). */
static void point_in(SoakRng *r, const RobotParameter *P, double m, double p[3])
{
    double rad = (P->WorkspaceRadius - m) * sqrt(soak_u01(r));
    double a = soak_uniform(r, 0.0, TWO_PI);
    p[0] = rad * cos(a);
    p[2] = rad * sin(a);
    p[1] = soak_uniform(r, P->WorkspaceYMin + m, P->WorkspaceYMax - m);
}

/* A point outside: through the wall, the floor or the ceiling by 2 .. 200 mm. */
static void point_out(SoakRng *r, const RobotParameter *P, double p[3])
{
    point_in(r, P, SOAK_WS_MARGIN, p);
    double by = soak_uniform(r, 0.002, 0.2);
    int side = (int)(soak_u01(r) * 3.0);
    if (side == 0) {
        double a = soak_uniform(r, 0.0, TWO_PI);
        p[0] = (P->WorkspaceRadius + by) * cos(a);
        p[2] = (P->WorkspaceRadius + by) * sin(a);
    } else {
        p[1] = side == 1 ? P->WorkspaceYMin - by : P->WorkspaceYMax + by;
    }
}

static double dist3(const double a[3], const double b[3])
{
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* A valid move from p: a target inside, an acceleration whose peak speed stays within
 * SOAK_V_PEAK_MAX (v_peak = 1.875 d / tf = 1.875 sqrt(3 d acc / (10 sqrt 3))). */
static SoakAction move_valid(SoakRng *r, const double p[3], const RobotParameter *P)
{
    SoakAction a = {.kind = ACT_COMMAND, .what = "move"};
    double t[3];
    point_in(r, P, SOAK_WS_MARGIN, t);
    double d = dist3(p, t);
    double acc = soak_uniform(r, SOAK_ACC_MIN, SOAK_ACC_MAX);
    double acc_v = d > 0.0 ? pow(SOAK_V_PEAK_MAX / 1.875, 2) * 10.0 * sqrt(3.0) / (3.0 * d) : acc;
    if (acc > acc_v)
        acc = acc_v;
    a.cmd = (MainCommand){.code = CMD_MOVE, .target = {t[0], t[1], t[2]}, .acc = acc};
    a.tf = soak_move_tf(d, acc);
    return a;
}

static SoakAction line_jog(SoakRng *r)
{
    SoakAction a = {.kind = ACT_COMMAND, .what = "line jog"};
    double d[3], n;
    do {   /* a direction uniform on the sphere (rejection; ends with probability 1) */
        for (int i = 0; i < 3; i++)
            d[i] = soak_uniform(r, -1.0, 1.0);
        n = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    } while (n > 1.0 || n < 1e-3);
    a.cmd = (MainCommand){.code = CMD_JOG_LINE, .dir = {d[0], d[1], d[2]},
                          .speed = soak_uniform(r, SOAK_JOG_V_MIN, SOAK_JOG_V_MAX),
                          .acc = soak_uniform(r, SOAK_JOG_ACC_MIN, SOAK_JOG_ACC_MAX),
                          .profile = soak_chance(r, 0.5)};
    return a;
}

/* A circle through p in the plane y = p[1]; inside the cylinder (valid) or crossing its
 * wall (invalid: Main1's check must refuse it). Speeds within the MODEL.md circle's. */
static SoakAction circle(SoakRng *r, const double p[3], const RobotParameter *P, int valid)
{
    SoakAction a = {.kind = ACT_COMMAND, .what = valid ? "circle jog" : "circle out of workspace"};
    double R = P->WorkspaceRadius, rad = 0.0, c[2] = {0.0, 0.0};
    int found = 0;
    for (int k = 0; k < 16 && !found; k++) {   /* bounded: else a move instead */
        rad = soak_uniform(r, SOAK_CIRCLE_R_MIN, SOAK_CIRCLE_R_MAX);
        double al = soak_uniform(r, 0.0, TWO_PI);
        c[0] = p[0] + rad * cos(al);
        c[1] = p[2] + rad * sin(al);
        double out = hypot(c[0], c[1]) + rad;
        found = valid ? out <= R - SOAK_WS_MARGIN : out >= R + 0.002;
    }
    if (!found)
        return move_valid(r, p, P);
    double w = soak_uniform(r, SOAK_CIRCLE_W_MIN, fmin(SOAK_CIRCLE_W_MAX, SOAK_CIRCLE_V_MAX / rad));
    double acc = soak_uniform(r, 0.25, 1.0) * fmin(SOAK_CIRCLE_A_MAX, SOAK_ACC_MAX / rad);
    a.cmd = (MainCommand){.code = CMD_JOG_CIRCLE, .centre = {c[0], 0.0, c[1]}, .speed = w,
                          .acc = acc, .profile = soak_chance(r, 0.5)};
    a.ws_invalid = !valid;
    return a;
}

/* Commands Main1 must refuse at rest, whatever its state: bad numbers, unknown codes. */
static SoakAction bad_input(SoakRng *r, const double p[3])
{
    SoakAction a = {.kind = ACT_COMMAND, .must_refuse = 1};
    switch ((int)(soak_u01(r) * 7.0)) {
    case 0:
        a.what = "move to NaN";
        a.cmd = (MainCommand){.code = CMD_MOVE, .target = {NAN, p[1], p[2]}, .acc = 50.0};
        break;
    case 1:
        a.what = "move with acc <= 0";
        a.cmd = (MainCommand){.code = CMD_MOVE, .target = {p[0], p[1] - 0.05, p[2]},
                              .acc = -soak_uniform(r, 0.0, 100.0)};
        break;
    case 2:
        a.what = "move with acc inf";
        a.cmd = (MainCommand){.code = CMD_MOVE, .target = {p[0], p[1] - 0.05, p[2]}, .acc = INFINITY};
        break;
    case 3:
        a.what = "line jog without direction";
        a.cmd = (MainCommand){.code = CMD_JOG_LINE, .speed = 0.2, .acc = 5.0};
        break;
    case 4:
        a.what = "circle of radius 0";
        a.cmd = (MainCommand){.code = CMD_JOG_CIRCLE, .centre = {p[0], 0.0, p[2]}, .speed = 5.0,
                              .acc = 100.0};
        break;
    case 5:
        a.what = "jog speed at rest";
        a.cmd = (MainCommand){.code = CMD_JOG_SPEED, .speed = 0.3, .acc = 5.0};
        break;
    default:
        a.what = "unknown command code";
        a.cmd = (MainCommand){.code = 12 + (int32_t)(soak_u01(r) * 100.0)};
        break;
    }
    return a;
}

/* A parameter set the operator sends: valid and different (payload, friction, a controller
 * that believes another mass), or one robot_param_validate must refuse. */
static SoakAction param_set(SoakRng *r, const RobotParameter *base, int valid)
{
    SoakAction a = {.kind = ACT_PARAM, .param_valid = valid, .P = *base};
    RobotParameter *P = &a.P;
    if (valid) {
        switch ((int)(soak_u01(r) * 4.0)) {
        case 0:
            a.what = "param: payload";
            P->MassLoad = soak_uniform(r, 0.0, 0.35); /* MODEL.md: 5.8 N m at 160 m/s^2 with 0.35 kg */
            break;
        case 1:
            a.what = "param: friction";
            P->FrictionCoulomb *= soak_uniform(r, 0.5, 1.5);
            break;
        case 2:
            a.what = "param: travelling plate mass";
            P->MassTravel *= soak_uniform(r, 0.8, 1.2);
            break;
        default:
            a.what = "param: the true set";
            break;
        }
        return a;
    }
    switch ((int)(soak_u01(r) * 6.0)) {
    case 0:
        a.what = "param: GearRatio < 0";
        P->GearRatio = -P->GearRatio;
        break;
    case 1:
        a.what = "param: MassLoad < 0";
        P->MassLoad = -soak_uniform(r, 0.01, 1.0);
        break;
    case 2:
        a.what = "param: MassLoad 1e308";
        P->MassLoad = 1e308;
        break;
    case 3:
        a.what = "param: ThetaMin > ThetaMax";
        P->ThetaMin = P->ThetaMax + 0.1;
        break;
    case 4:
        a.what = "param: l3 NaN";
        P->l3 = NAN;
        break;
    default:
        a.what = "param: WorkspaceRadius < 0";
        P->WorkspaceRadius = -0.45;
        break;
    }
    return a;
}

/* A valid-looking move or circle whose safe stop leaves the workspace: Main1 must refuse it. */
static SoakAction predict_stop(SoakAction a, const double p[3], const RobotParameter *P,
                               const SoakStopRule *stop)
{
    double t_s, ex, home[3], z[3] = {0.0, 0.0, 0.0};
    int leaves = 0;
    if (!stop || !(stop->a_q > 0.0) || a.ws_invalid || a.kind != ACT_COMMAND)
        return a;
    if (a.cmd.code == CMD_MOVE)
        leaves = soak_stop_move_leaves(P, p, a.cmd.target, a.cmd.acc, stop->a_q, stop->dt, &t_s, &ex);
    else if (a.cmd.code == CMD_HOME && kin_forward(P, z, home, NULL) == KIN_OK)
        leaves = soak_stop_move_leaves(P, p, home, a.cmd.acc, stop->a_q, stop->dt, &t_s, &ex);
    else if (a.cmd.code == CMD_JOG_CIRCLE) {
        double dx = p[0] - a.cmd.centre[0], dz = p[2] - a.cmd.centre[2];
        double c[3] = {a.cmd.centre[0], p[1], a.cmd.centre[2]};
        leaves = soak_stop_circle_leaves(P, c, hypot(dx, dz), atan2(dx, dz), a.cmd.speed,
                                         stop->a_q, stop->dt, &ex);
    }
    if (leaves) {
        a.ws_invalid = 1;
        a.what = a.cmd.code == CMD_JOG_CIRCLE ? "circle whose safe stop leaves"
                 : a.cmd.code == CMD_HOME     ? "home whose safe stop leaves"
                                              : "move whose safe stop leaves";
    }
    return a;
}

static SoakAction gen_at_rest(SoakRng *r, const double p[3], const RobotParameter *P,
                              const RobotParameter *base);

SoakAction soak_gen_at_rest(SoakRng *r, const double p[3], const RobotParameter *P,
                            const RobotParameter *base, const SoakStopRule *stop)
{
    return predict_stop(gen_at_rest(r, p, P, base), p, P, stop);
}

static SoakAction gen_at_rest(SoakRng *r, const double p[3], const RobotParameter *P,
                              const RobotParameter *base)
{
    enum { MOVE, HOME, LINE, CIRCLE, MOVE_OUT, CIRCLE_OUT, BAD, FF, PARAM_OK, PARAM_BAD,
           MOTORS_OFF, STOP, RESET, IDLE, NKIND };
    static const double w[NKIND] = {46, 6, 10, 8, 4, 2, 4, 5, 3, 3, 2, 1, 1, 5};
    SoakAction a = {.kind = ACT_COMMAND};
    switch (pick(r, w, NKIND)) {
    case MOVE:
        return move_valid(r, p, P);
    case HOME:
        a.what = "home";
        a.cmd = (MainCommand){.code = CMD_HOME, .acc = soak_uniform(r, SOAK_ACC_MIN, 80.0)};
        return a;
    case LINE:
        return line_jog(r);
    case CIRCLE:
        return circle(r, p, P, 1);
    case MOVE_OUT: {
        double t[3];
        point_out(r, P, t);
        a.what = "move out of workspace";
        a.cmd = (MainCommand){.code = CMD_MOVE, .target = {t[0], t[1], t[2]},
                              .acc = soak_uniform(r, SOAK_ACC_MIN, SOAK_ACC_MAX)};
        a.ws_invalid = 1;
        return a;
    }
    case CIRCLE_OUT:
        return circle(r, p, P, 0);
    case BAD:
        return bad_input(r, p);
    case FF:
        a.what = "feed-forward source";
        a.cmd = (MainCommand){.code = CMD_FF_SOURCE, .ff = (int32_t)(soak_u01(r) * 4.0),
                              .switchspeed = soak_uniform(r, 0.1, 1.0)};
        if (soak_chance(r, 0.1)) {
            a.what = "feed-forward source out of range";
            a.cmd.ff = 4 + (int32_t)(soak_u01(r) * 10.0);
            a.must_refuse = 1;
        }
        return a;
    case PARAM_OK:
        return param_set(r, base, 1);
    case PARAM_BAD:
        return param_set(r, base, 0);
    case MOTORS_OFF:
        a.what = "motors off";
        a.cmd = (MainCommand){.code = CMD_MOTORS_OFF};
        return a;
    case STOP:
        a.what = "stop at rest";
        a.cmd = (MainCommand){.code = CMD_STOP};
        return a;
    case RESET:
        a.what = "reset at rest";
        a.cmd = (MainCommand){.code = CMD_RESET};
        return a;
    default:
        a.kind = ACT_IDLE;
        a.what = "idle";
        a.idle_cycles = (uint32_t)soak_uniform(r, 1.0, 250.0);   /* up to 0.1 s */
        return a;
    }
}

SoakAction soak_gen_in_motion(SoakRng *r, int state, int jog_circle, int refuse_safe)
{
    SoakAction a = {.kind = ACT_NONE};
    if (soak_chance(r, 1.0 / 2500.0)) {   /* ~ one stop per second of motion */
        a.kind = ACT_COMMAND;
        a.what = "stop";
        a.cmd = (MainCommand){.code = CMD_STOP};
    } else if (state == STATE_JOGGING && soak_chance(r, 1.0 / 1500.0)) {
        a.kind = ACT_COMMAND;
        a.what = "jog speed";
        a.cmd = jog_circle
            ? (MainCommand){.code = CMD_JOG_SPEED, .speed = soak_uniform(r, SOAK_CIRCLE_W_MIN, 8.0),
                            .acc = soak_uniform(r, 50.0, 400.0)}
            : (MainCommand){.code = CMD_JOG_SPEED, .speed = soak_uniform(r, SOAK_JOG_V_MIN, SOAK_JOG_V_MAX),
                            .acc = soak_uniform(r, SOAK_JOG_ACC_MIN, SOAK_JOG_ACC_MAX)};
    } else if (refuse_safe && soak_chance(r, 1.0 / 2000.0)) {
        static const int32_t busy[] = {CMD_MOVE, CMD_HOME, CMD_JOG_LINE, CMD_JOG_CIRCLE,
                                       CMD_FF_SOURCE, CMD_PARAM_SET, CMD_MOTORS_ON, CMD_MOTORS_OFF};
        a.kind = ACT_COMMAND;
        a.what = "command while moving";
        a.must_refuse = 1;
        a.cmd = (MainCommand){.code = busy[(int)(soak_u01(r) * 8.0)], .target = {0.0, -0.75, 0.0},
                              .dir = {1.0, 0.0, 0.0}, .centre = {0.1, 0.0, 0.0}, .speed = 0.2,
                              .acc = 50.0, .ff = MODEL_FF_EXACT, .switchspeed = 0.5};
    }
    return a;
}
