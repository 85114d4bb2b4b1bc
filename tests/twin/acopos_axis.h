/* acopos_axis.h -- the drive tests' own plant: one rigid axis, motor side,
 *     J dω/dt = kt i + tau_ext - Fc sign(ω) - b ω - (brake: up to brake_torque opposing),
 * integrated exactly over each 50 us sample with the current held (the linear ODE between
 * sign changes of ω has a closed-form solution; a zero crossing inside the sample is found
 * exactly and the stick condition |kt i + tau_ext| <= Fc (+ brake) checked there), so the
 * drive is checked independently of the full robot plant, with no integration error of its own.
 * Also the axis' parameters from MODEL.md (robot_param_default, dyn_theta_model at home). */
#ifndef TESTS_TWIN_ACOPOS_AXIS_H
#define TESTS_TWIN_ACOPOS_AXIS_H

#include <math.h>
#include <stdio.h>
#include <string.h>
#include "twin/acopos_drive.h"
#include "twin/drive_params.h"
#include "robot/dynamics.h"

typedef struct AxisPlant {
    double J;            /* kg m^2, motor side */
    double kt;           /* N m/A: the motor's true torque constant */
    double fc;           /* N m: Coulomb friction */
    double b;            /* N m s/rad: viscous friction (> 0) */
    double tau_ext;      /* N m: a constant external torque (gravity at home), added */
    double brake_torque; /* N m: holding torque of the brake */
    double theta, omega; /* rad, rad/s */
} AxisPlant;

/* Advance h [s] with current i [A] held and the brake as given. At most 3 segments. */
static inline void axis_step(AxisPlant *pl, double i, int brake_closed, double h)
{
    double u = pl->kt * i + pl->tau_ext;
    double fs = pl->fc + (brake_closed ? pl->brake_torque : 0.0);
    double T = pl->J / pl->b;
    int seg;
    for (seg = 0; seg < 3 && h > 0; seg++) {
        double s, w_inf, w0 = pl->omega, t = h, e;
        if (w0 == 0.0) {
            if (fabs(u) <= fs)
                return; /* sticks: static friction takes the torque */
            s = u > 0 ? 1.0 : -1.0;
        } else {
            s = w0 > 0 ? 1.0 : -1.0;
        }
        w_inf = (u - s * fs) / pl->b;
        if (w_inf * s < 0) { /* decelerating towards a stop: does it reach 0 within h? */
            double t0 = T * log((w0 - w_inf) / (0.0 - w_inf));
            if (t0 < h)
                t = t0;
        }
        e = -expm1(-t / T); /* 1 - exp(-t/T), exact for the small t/T of a 50 us sample */
        pl->theta += w_inf * t + (w0 - w_inf) * T * e;
        pl->omega = t < h ? 0.0 : w_inf + (w0 - w_inf) * (1.0 - e);
        h -= t;
    }
}

/* MODEL.md's axis 1 (or 4) at home: J = M_theta,ii(0) / r^2, which already holds the rotor and
 * gear inertia (dyn_theta_model puts them on the arm side); friction of axes 1-3 (thesis 4.4):
 * Fc = FrictionCoulomb, b = the first segment's slope FrictionTorque1 / FrictionSpeed1 (axis 4,
 * which MODEL.md gives no friction, only b: the plant formula needs b > 0, a bearing loss); gravity
 * at home = the holding torque dyn_inverse_dynamics gives at rest. */
static inline void axis_from_model(AxisPlant *pl, int axis, double kt)
{
    RobotParameter P;
    double th[4] = {0, 0, 0, 0}, M[16], bias[4], tau[4];
    double r;
    robot_param_default(&P);
    r = axis == 3 ? P.GearRatioAxis4 : P.GearRatio;
    memset(pl, 0, sizeof *pl);
    if (dyn_theta_model(&P, th, th, M, bias) != DYN_OK ||
        dyn_inverse_dynamics(&P, th, th, th, 0, tau) != DYN_OK)
        return; /* J stays 0: the caller's assertions fail */
    pl->J = M[axis * 5] / (r * r);
    pl->kt = kt;
    pl->fc = axis == 3 ? 0.0 : P.FrictionCoulomb;
    pl->b = P.FrictionTorque1 / P.FrictionSpeed1;
    pl->tau_ext = -tau[axis]; /* the plant feels gravity as -holding torque */
    pl->brake_torque = 2.0 * P.MotorTorqueMax;
}

/* One 50 us sample of drive + plant. Returns the current. */
static inline double axis_sample(AcoposDrive *d, AxisPlant *pl, const DriveCommand *cmd)
{
    int brake_closed = 1;
    double i = acopos_sample(d, cmd, pl->theta, pl->omega, &brake_closed);
    axis_step(pl, i, brake_closed, ACOPOS_CURRENT_SAMPLE_NS * 1e-9);
    return i;
}

/* The drive tests' fixture: axis 1 of the twin's drive table (twin/acopos.params)
 * into *p and its plant at home (axis_from_model, the file's torque constant) into *pl;
 * 0, or -1 with the file's error on stderr. */
static inline int acopos_axis1_load(AcoposParams *p, AxisPlant *pl)
{
    DriveParamSet set;
    ParseError e;
    if (drive_params_load("twin/acopos.params", &set, &e) != 0) {
        fprintf(stderr, "%s:%d: %s\n", e.file, e.line, e.reason);
        return -1;
    }
    *p = set.axis[0];
    axis_from_model(pl, 0, p->torque_constant);
    return 0;
}

#endif
