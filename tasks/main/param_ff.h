/* param_ff.h -- the values of the drive's parameter feed-forward (thesis Fig. 6.4, 9.5, 9.6.2)
 * computed from the parameter set in force: Main1 writes them to the drives (Axis_0i.request)
 * while the operator chooses ff = param, and 0 otherwise (6.2). Motor side, SI units. */
#ifndef PARAM_FF_H
#define PARAM_FF_H

#include "robot/robot_param.h"

typedef struct ParamFf {
    /* per axis 0..3 */
    double torque_load[4]; /* N m: the gravity torque at arm angle 0 (home), whole robot: the
                            * static torque of MODEL.md's inverse dynamics at theta = 0 */
    double kv_torque[4];   /* N m s/rad: FrictionTorque1 / FrictionSpeed1, the slope of the
                            * friction model's first interval (axes 1-3; axis 4 has none) */
    double inertia[4];     /* kg m^2: the mass-matrix diagonal at home over r^2 = MotorInertia
                            * + GearInertia + upper arm (Inertial4 + l4center^2 MassUpperarm)/r^2
                            * + the forearm / plate / 4th-axis share at home (9.6.2's increase) */
    double torque_pos[4];  /* N m: +FrictionCoulomb (axes 1-3) */
    double torque_neg[4];  /* N m: -FrictionCoulomb (axes 1-3) */
} ParamFf;

/* 0 with *out filled, or -1 (the model has no answer at home: *out zeroed). Not cyclic work
 * (one inverse-dynamics and one mass-matrix evaluation): Main1 calls it when a parameter set
 * comes into force. */
int param_ff_compute(const RobotParameter *P, ParamFf *out);

#endif
