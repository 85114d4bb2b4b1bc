/* exper_internal.h -- what the experiment files share: result filling, the torque-constant
 * calibration (9.1 first, as the thesis did), the friction passes. Internal. */
#ifndef EXPER_INTERNAL_H
#define EXPER_INTERNAL_H

#include <stddef.h>

#include "twin/experiments/exper.h"
#include "twin/experiments/exper_rig.h"

#define EXPER_OMEGA1 200.0   /* rad/s motor: thesis 9.3 */
#define EXPER_OMEGA2 400.0
#define EXPER_ACC1 6283.0    /* rad/s^2 motor: thesis 9.4.1 */
#define EXPER_ACC2 12566.0

/* The result of one speed: up and down passes through theta = 0. */
typedef struct ExperFriction {
    double omega, tau_up, tau_down;
    double friction;   /* (down - up) / 2: Coulomb + speed-dependent at omega */
    double gravity;    /* -(down + up) / 2: tau_g (+ the centrifugal torque at speed) */
} ExperFriction;

void exper_put(ExperResult *r, const char *key, double measured, double truth);
void exper_fig(ExperResult *r, const char *key, double value);

int exper_kt_factor(const ExperSetup *s, double *f, double *hold, char *why, size_t nwhy);
int exper_calibrated(const ExperSetup *s, DriveParamSet *dp, double *f, char *why, size_t nwhy);
int exper_friction_at(const ExperSetup *s, const DriveParamSet *dp, double omega,
                      ExperFriction *out, char *why, size_t nwhy);
int exper_coulomb_fit(const ExperSetup *s, const DriveParamSet *dp, double *tau_c,
                      double *tau_g, char *why, size_t nwhy);

#endif
