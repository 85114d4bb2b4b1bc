/* param_ff.c -- the drive's parameter feed-forward from the model (param_ff.h). Thesis 9.5:
 * "a simplification is made which sets the theoretically calculated torque at angle zero" for
 * torque_load, kv_torque "the proportional value used in the first interval in the friction
 * model", inertia "the inertia for the motor ... plus the inertia for the arm recalculated to
 * its equivalence at the motor"; 9.6.2 raises torque_load and inertia for the full robot.
 * Here the full robot's values come from the model itself: the static torque and the
 * mass-matrix diagonal of MODEL.md's dynamics at home, which are exactly the single-arm values
 * plus the share of the forearms, springs, plate, payload and 4th axis seen at that pose. */
#include "tasks/main/param_ff.h"

#include <string.h>

#include "robot/dynamics.h"

int param_ff_compute(const RobotParameter *P, ParamFf *out)
{
    static const double home[4] = {0.0, 0.0, 0.0, 0.0};
    double tau[4], M[16], b[4];
    memset(out, 0, sizeof *out);
    if (dyn_inverse_dynamics(P, home, home, home, 0, tau) != DYN_OK ||
        dyn_theta_model(P, home, home, M, b) != DYN_OK)
        return -1;
    for (int i = 0; i < 4; i++) {
        double r = i < 3 ? P->GearRatio : P->GearRatioAxis4;
        out->torque_load[i] = tau[i];
        out->inertia[i] = M[5 * i] / (r * r);   /* arm side M_ii -> motor side */
        if (i < 3 && P->FrictionSpeed1 > 0.0) {
            out->kv_torque[i] = P->FrictionTorque1 / P->FrictionSpeed1;
            out->torque_pos[i] = P->FrictionCoulomb;
            out->torque_neg[i] = -P->FrictionCoulomb;
        }
    }
    return 0;
}
