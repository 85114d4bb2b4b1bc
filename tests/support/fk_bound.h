/* fk_bound.h -- a numerical bound of the forward kinematics' second derivative over the
 * workspace cylinder: how far the TCP can leave a straight line while the arm angles move along
 * a straight line in joint space (the bus master's path-keeping stop, plc_runtime/twin/sync_stop.h).
 * Test support: not cyclic code. */
#ifndef FK_BOUND_H
#define FK_BOUND_H

#include "robot/robot_param.h"

/* Grid points per axis of fk_hessian_bound's grid over the cylinder's bounding box. */
#define FK_BOUND_GRID 21

/* H [m/rad^2] = max over an n x n x n grid of the cylinder grown by margin_m (each point reached
 * by IK within the arm limits) of sqrt(sum_p sum_jk (d^2 FK_p / d theta_j d theta_k)^2), the
 * Frobenius norm of FK's Hessian, which bounds |D^2 FK(theta)[d, d]| for every unit d (each
 * component's |d^T H_p d| <= its spectral norm <= its Frobenius norm). Central differences at
 * 1e-4 rad (their error ~1e-8 of the value). Negative when no grid point was reachable. */
double fk_hessian_bound(const RobotParameter *P, int n, double margin_m);

/* The bow of the TCP's curve c(u) = FK(th0 + u dth), u in [0, 1], away from a line of unit
 * direction dir tangent to it at u = 0: by Taylor's remainder, the distance of c(u) from that
 * line is at most max_u |P c''(u)| / 2 with P the projection normal to dir and c'' =
 * D^2 FK[dth, dth]; returns that bound [m], c'' taken by central differences at n + 1 points of
 * the segment. dir NULL: no projection, max_u |c''(u)| / 2 (a quarter of it bounds the
 * distance of c from its chord c(0) c(1)). -1 when FK fails on it. */
double fk_segment_bow(const RobotParameter *P, const double th0[3], const double dth[3],
                      const double dir[3], int n);

#endif
