/* exper_rig.c -- the experiments' test rig (exper_rig.h): a twin with axis 1 under command and
 * the other axes clamped by their brakes, a per-bus-cycle record of axis 1's drive status, the
 * trapezoidal profile of the constant-speed and constant-acceleration runs, and the plant's
 * truths the results are compared with. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plc_runtime/plc_command.h"
#include "twin/experiments/exper_rig.h"
#include "robot/dynamics.h"

void rig_drive_corrected(const DriveParamSet *in, double f, DriveParamSet *out)
{
    *out = *in;
    out->axis[0].torque_constant *= f;
    out->axis[0].speed_kv /= f;
}

/* One bus cycle; the status of axis 1 lands in g->st. */
static void cycle(ExperRig *g) { twin_bus_cycle(&g->tw, g->cmd, g->st); }

int rig_start(ExperRig *g, const DriveParamSet *dp, const PlantParams *pp, double theta1,
              int mode, double torque, char *why, size_t nwhy)
{
    const double theta0[4] = {theta1, 0.0, 0.0, 0.0};
    ParseError err;
    memset(g, 0, sizeof *g);
    if (twin_init(&g->tw, dp, pp, theta0, &err) != 0) {
        char text[PARSE_ERROR_TEXT_MAX];
        snprintf(why, nwhy, "the twin refused to start: %s",
                 parse_error_text(&err, text, sizeof text));
        return -1;
    }
    memset(g->cmd, 0, sizeof g->cmd);
    for (int n = 0; n < RIG_ROUND_TRIP + 1; n++) /* statuses of the powered-up drives */
        cycle(g);
    /* A twin created away from theta = 0 powers up with an OVERSPEED fault on axis 1 (its
     * first speed sample differentiates the jump of the resolver from 0 to the start angle):
     * acknowledged as an engineer would, with a FAULT_RESET edge. */
    if (g->st[0].status & DRIVE_ST_FAULT) {
        g->cmd[0].control = DRIVE_CTRL_FAULT_RESET;
        for (int n = 0; n < RIG_ROUND_TRIP + 2; n++)
            cycle(g);
        g->cmd[0].control = 0;
        for (int n = 0; n < RIG_ROUND_TRIP + 1; n++)
            cycle(g);
    }
    if (!(g->st[0].status & DRIVE_ST_READY)) {
        snprintf(why, nwhy, "drive 1 not ready (error %d)", g->st[0].error_id);
        return -1;
    }
    /* Enable on the actual position (no jump), then open the brake and wait for it: the
     * brake delay plus the round trip, then 10 ms for the loops to settle. */
    g->s0 = g->st[0].s_act;
    g->cmd[0].mode = mode;
    g->cmd[0].s_set = g->s0;
    g->cmd[0].torque_load = torque;
    g->cmd[0].control = DRIVE_CTRL_ENABLE | DRIVE_CTRL_BRAKE_RELEASE;
    int wait = (int)ceil(dp->axis[0].brake_delay / RIG_T) + RIG_ROUND_TRIP + 25;
    for (int n = 0; n < wait; n++)
        cycle(g);
    if ((g->st[0].status & (DRIVE_ST_ENABLED | DRIVE_ST_BRAKE_OPEN)) !=
        (DRIVE_ST_ENABLED | DRIVE_ST_BRAKE_OPEN)) {
        snprintf(why, nwhy, "drive 1 did not enable with its brake open (status 0x%x, error %d)",
                 g->st[0].status, g->st[0].error_id);
        return -1;
    }
    return 0;
}

int rig_run(ExperRig *g, RigRefFn fn, void *ctx, double t_end, char *why, size_t nwhy)
{
    int n_cmd = (int)ceil(t_end / RIG_T);
    int total = n_cmd + RIG_ROUND_TRIP;
    RigRef *refs = calloc((size_t)total, sizeof *refs);
    free(g->rec);
    g->rec = calloc((size_t)total, sizeof *g->rec);
    g->nrec = 0;
    if (!refs || !g->rec) {
        free(refs);
        snprintf(why, nwhy, "out of memory for %d samples", total);
        return -1;
    }
    int rc = 0;
    double true_ring[3] = {0, 0, 0}; /* the plant's motor angle after the last bus cycles */
    for (int n = 0; n < total; n++) {
        RigRef r;
        double t = (n < n_cmd ? n : n_cmd - 1) * RIG_T;
        if (plc_command_stopping()) {   /* SIGINT, SIGTERM, SIGHUP: no result to give */
            snprintf(why, nwhy, "interrupted by a signal (SIGINT, SIGTERM or SIGHUP): no result");
            rc = -1;
            break;
        }
        if (fn(ctx, t, &r) != 0) {
            snprintf(why, nwhy, "the reference failed at t = %g s", t);
            rc = -1;
            break;
        }
        refs[n] = r;
        if (g->cmd[0].mode == DRIVE_MODE_POSITION)
            g->cmd[0].s_set = g->s0 + r.s;
        g->cmd[0].torque_load = r.torque_load;
        double th[4], om[4];
        true_ring[n % 3] = NAN;
        cycle(g);
        /* The status this cycle published was measured at the start of the previous bus
         * cycle: the plant state two cycles back (after cycle n - 2). */
        double theta_true = true_ring[(n + 1) % 3];
        plant_motor_state(g->tw.plant, th, om);
        true_ring[n % 3] = th[0];
        /* The status of this bus cycle answers the command of RIG_ROUND_TRIP cycles ago. */
        if (n >= RIG_ROUND_TRIP) {
            RigSample *s = &g->rec[g->nrec++];
            s->t = (n - RIG_ROUND_TRIP) * RIG_T;
            s->ref = refs[n - RIG_ROUND_TRIP];
            s->s_act = g->st[0].s_act - g->s0;
            s->v_act = g->st[0].v_act;
            s->torque_act = g->st[0].torque_act;
            s->lag_error = g->st[0].lag_error;
            s->theta_m_true = theta_true - g->s0;
            s->status = g->st[0].status;
            s->error_id = g->st[0].error_id;
        }
        if (g->st[0].status & DRIVE_ST_FAULT) {
            snprintf(why, nwhy, "drive 1 faulted (error %d) at t = %.4f s", g->st[0].error_id,
                     t);
            rc = -1;
            break;
        }
    }
    free(refs);
    return rc;
}

void rig_free(ExperRig *g)
{
    free(g->rec);
    g->rec = NULL;
    twin_free(&g->tw);
}

void trapezoid_init(Trapezoid *p, double dir, double acc, double omega, double d_const,
                    double j_ff)
{
    p->j_ff = j_ff;
    p->dir = dir;
    p->acc = acc;
    p->omega = omega;
    p->d_const = d_const;
    p->t1 = omega / acc;
    p->t2 = p->t1 + d_const / omega;
    p->t3 = p->t2 + p->t1;
}

int trapezoid_ref(void *ctx, double t, RigRef *r)
{
    const Trapezoid *p = ctx;
    double d_acc = 0.5 * p->acc * p->t1 * p->t1, s, v, a;
    if (t <= 0.0) {
        s = v = a = 0.0;
    } else if (t < p->t1) {
        a = p->acc, v = p->acc * t, s = 0.5 * p->acc * t * t;
    } else if (t < p->t2) {
        a = 0.0, v = p->omega, s = d_acc + p->omega * (t - p->t1);
    } else if (t < p->t3) {
        double u = p->t3 - t;
        a = -p->acc, v = p->acc * u, s = 2.0 * d_acc + p->d_const - 0.5 * p->acc * u * u;
    } else {
        a = v = 0.0, s = 2.0 * d_acc + p->d_const;
    }
    r->s = p->dir * s;
    r->v = p->dir * v;
    r->a = p->dir * a;
    r->torque_load = p->j_ff * r->a;
    return 0;
}

int rig_mean_torque_window(const ExperRig *g, const Trapezoid *p, double s_mid, double w,
                           double settle, double j, double *mean)
{
    double sum = 0.0;
    int n = 0, first = -1, last = -1;
    for (int i = 0; i < g->nrec; i++) {
        const RigSample *s = &g->rec[i];
        if (s->t < p->t1 + settle || s->t >= p->t2 || fabs(s->s_act - s_mid) > w)
            continue;
        sum += s->torque_act;
        if (first < 0)
            first = i;
        last = i;
        n++;
    }
    *mean = n ? sum / n : NAN;
    /* The speed is not quite constant over a window (the speed loop's ripple): its mean
     * acceleration, from the resolver's positions at both ends (10 samples each: 0.03 rad/s
     * resolution), times the inertia, is taken off the mean torque. */
    const int k = 10;
    if (n > 3 * k && last - first + 1 == n) {
        const RigSample *r = g->rec;
        double v0 = (r[first + k].s_act - r[first].s_act) / (r[first + k].t - r[first].t);
        double v1 = (r[last].s_act - r[last - k].s_act) / (r[last].t - r[last - k].t);
        double dt = r[last - k / 2].t - r[first + k / 2].t;
        *mean -= j * (v1 - v0) / dt;
    }
    return n;
}

double truth_holding_torque(const RobotParameter *P)
{
    const double z[4] = {0, 0, 0, 0};
    double tau[4];
    if (dyn_inverse_dynamics(P, z, z, z, 0, tau) != DYN_OK)
        return NAN;
    return tau[0];
}

double truth_inertia(const RobotParameter *P)
{
    const double z[4] = {0, 0, 0, 0};
    double M[16], b[4];
    if (dyn_theta_model(P, z, z, M, b) != DYN_OK)
        return NAN;
    return M[0] / (P->GearRatio * P->GearRatio);
}
