"""jacobian.py -- generated/delta_jacobian.{c,h}: the velocity kinematics from the closure
constraints (thesis task "Jacobian"): pd = J thd with J = -Phi_p^-1 Phi_th, for a
consistent (theta, p). The plate acceleration is the DAE's own (delta_dynmodel1_step,
robot/dynmodel.c dynmodel_evaluate), so it is not emitted a second time here."""
import functools

from . import dae
from .emit_c import Function, Output, file_pair

TITLE = "delta_jacobian"
PURPOSE = [
    "Jacobian: velocity kinematics from Phi_i = |B_i - E_i|^2 - l3^2.",
    "Inputs: theta, dtheta of the axes, the plate centre p. Outputs: J = dp/dth (3x3,",
    "th4 does not move the plate) and dp = J dtheta. State: none.",
]


@functools.lru_cache(maxsize=None)
def fn_velocity():
    return Function(
        "delta_jacobian_velocity", "plate velocity dp = J dtheta and the Jacobian J",
        [dae.arg_theta(), dae.arg_dtheta(), dae.arg_p()],
        [Output("J", list(dae.jacobian_matrix()), "row-major 3x3 dp/dth [m/rad]"),
         Output("dp", dae.plate_velocity(), "plate velocity [m/s]"),
         dae.sigma_measure()],
        checks=dae.CHECKS)


FUNCTIONS = [fn_velocity]


FILES = file_pair(TITLE, PURPOSE, FUNCTIONS, "DELTA_JACOBIAN_H")
