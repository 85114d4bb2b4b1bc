/* reference.h -- the reference data the C tests, the fixtures and the figures share, in
 * one place: the thesis reference moves of MODEL.md (chapter 9.6), the cycle time of task
 * class #1, the MODEL.md home pose and the rounding it is given with. Header-only. */
#ifndef TESTS_SUPPORT_REFERENCE_H
#define TESTS_SUPPORT_REFERENCE_H

#include "robot/kinematics.h"
#include "robot/robot_param.h"

/* MODEL.md: an implementation of the model matches its test vectors
 * (shared/vectors/model-vectors.json) to 1e-9 (absolute for kinematics, relative to the
 * largest torque for the inverse dynamics). */
#define REF_VECTOR_TOL 1e-9

/* s, the cycle time of task class #1 on the X20CP1486 (thesis 8.2, Figure 8.1). */
#define REF_CYCLE_S 4e-4

/* MODEL.md: home (θ = 0) puts the plate centre at (0, -0.6545, 0) m, given to 4 decimals:
 * a test of home against these literals allows half a unit of the last digit. The exact
 * home is ref_home() below, from the kinematics. */
#define REF_HOME_Y_MODEL_M (-0.6545)
#define REF_HOME_ROUNDING_M 5e-5
#define REF_HOME_MODEL {0.0, REF_HOME_Y_MODEL_M, 0.0}

/* The two reference targets of the point-to-point moves from home [m]. The brace forms
 * are for tables of moves (an initialiser cannot copy an array). */
#define REF_TARGET1 {-0.1, -0.75, 0.3}
#define REF_TARGET2 {0.3, -0.8, 0.0}
static const double ref_home_model[3] = REF_HOME_MODEL;
static const double ref_target1[3] = REF_TARGET1;
static const double ref_target2[3] = REF_TARGET2;

/* Maximum accelerations of the reference moves [m/s²]: target 1 at 80 and at 100,
 * target 2 at 160. */
#define REF_ACC1_MPS2 80.0
#define REF_ACC1_FAST_MPS2 100.0
#define REF_ACC2_MPS2 160.0

/* The reference circle jog: centre (0, -0.7, 0) m, radius 0.2 m in the zx-plane, from
 * rest at φ = 0 up to 16 rad/s with 800 rad/s². */
#define REF_CIRCLE_CENTRE {0.0, -0.7, 0.0}
static const double ref_circle_centre[3] = REF_CIRCLE_CENTRE;
#define REF_CIRCLE_RADIUS_M 0.2
#define REF_CIRCLE_SPEED_RADPS 16.0
#define REF_CIRCLE_ACC_RADPS2 800.0

/* Home from the kinematics: the plate centre for θ = 0 under P. Returns 0, or -1 when P
 * has no home pose (the validator refuses such a set). */
static inline int ref_home(const RobotParameter *P, double p[3])
{
    static const double zero[3] = {0.0, 0.0, 0.0};
    return kin_forward(P, zero, p, NULL) == KIN_OK ? 0 : -1;
}

#endif
