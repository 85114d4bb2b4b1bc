/* fk_bound.h -- a numerical bound of the forward kinematics' second derivative along a straight
 * segment in joint space: how far the TCP can leave a straight line while the arm angles move
 * along one (the bus master's path-keeping stop, twin/sync_stop.h). The bound over
 * the whole workspace was too loose to use (tests/soak/README.md, finding 8). Test support. */
#ifndef FK_BOUND_H
#define FK_BOUND_H

#include "robot/robot_param.h"

/* The bow of the TCP's curve c(u) = FK(th0 + u dth), u in [0, 1], away from a line of unit
 * direction dir tangent to it at u = 0: by Taylor's remainder, the distance of c(u) from that
 * line is at most max_u |P c''(u)| / 2 with P the projection normal to dir and c'' =
 * D^2 FK[dth, dth]; returns that bound [m], c'' taken by central differences at n + 1 points of
 * the segment. dir NULL: no projection, max_u |c''(u)| / 2 (a quarter of it bounds the
 * distance of c from its chord c(0) c(1)). -1 when FK fails on it. */
double fk_segment_bow(const RobotParameter *P, const double th0[3], const double dth[3],
                      const double dir[3], int n);

#endif
