/* soak_stop.h -- the soak operator's own prediction of Main1's safe-stop rule (tasks/README.md,
 * STATE_CHECK_WORKSPACE): a path is refused when the bus master's common ramp
 * (twin/sync_stop.h) from one of its samples would end outside the workspace
 * cylinder. Computed independently of robot/path_workspace.c: the quintic of 5.1 sampled here,
 * kin_inverse / kin_joint_velocity for the arm angles and rates, kin_forward at the ramp's end. */
#ifndef SOAK_STOP_H
#define SOAK_STOP_H

#include "robot/robot_param.h"

/* The move p0 -> p1 at acc [m/s^2], sampled at dt [s] (the sampler's rows 0, dt, .., tf), the
 * speed of a sample the arm angles' difference to the previous one over dt (what the bus
 * master measures), T_s = max |w| GearRatio / a_q in whole dt, rounded up, a_q [rad/s^2] the
 * drives' quickstop_decel: 1 when the ramp's end FK(theta + w T_s / 2) of some sample lies
 * outside the cylinder by more than 0 (or is no pose), *t_s [s] and *excess [m] of the first. */
int soak_stop_move_leaves(const RobotParameter *P, const double p0[3], const double p1[3],
                          double acc, double a_q, double dt, double *t_s, double *excess);

/* The circle of radius r about centre (y of the plate) at w [rad/s], checked like Main1 does at
 * 360 points: the speed of a point w r along its tangent through the inverse Jacobian. 1 when a
 * ramp's end lies outside (or is no pose), *excess [m]. phi0: the start angle (from z to x). */
int soak_stop_circle_leaves(const RobotParameter *P, const double centre[3], double r,
                            double phi0, double w, double a_q, double dt, double *excess);

#endif
