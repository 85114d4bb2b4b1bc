"""dynmodel2.py -- generated/delta_dynmodel2.{c,h}: the projection of Dynamic model 2 (thesis
"NewDynamic"): one Newton update of the plate centre onto Phi(theta, p) = 0. The driver
(robot/dynmodel.c) repeats it up to CONITER times or until |Phi| < CONTOL, projects the
velocity with delta_jacobian_velocity and then takes the DynModel1 step."""
import functools

from . import dae
from .dae import PLATE
from .emit_c import Function, Output, file_pair
from .model import NC

TITLE = "delta_dynmodel2"
PURPOSE = [
    "Dynamic model 2 (thesis \"NewDynamic\"): constraint projection of the plate centre.",
    "Inputs: theta (th1..th3 used), the state p[3]. Output: the Newton update of p,",
    "Phi_p (p_new - p) = -Phi, with |Phi| of the p it started from. State: none",
    "here (the integrated state p, dp and lambda lives in the caller, robot/dynmodel.h).",
]


@functools.lru_cache(maxsize=None)
def fn_project():
    phi, phi_p, _, _, _ = dae.constraint_blocks()
    dp = dae.solve3(phi_p, [-phi[i] for i in range(NC)])
    return Function(
        "delta_dynmodel2_project", "one Newton step of p onto the position constraints",
        [dae.arg_theta(), dae.arg_p()],
        [Output("p_new", [PLATE[i] + dp[i] for i in range(3)], "projected plate centre [m]"),
         Output("phi_norm", [dae.norm(phi)], "|Phi| [m^2] at p (before the step)",
                kind="scalar"),
         dae.sigma_measure()],
        ["Quadratic convergence: |Phi| 1e-4 -> ~1e-8 -> ~1e-16 m^2 in two steps.",
         "*phi_norm is written also when singular (the caller may stop on it first)."],
        checks=dae.CHECKS)


FUNCTIONS = [fn_project]


FILES = file_pair(TITLE, PURPOSE, FUNCTIONS, "DELTA_DYNMODEL2_H")
