"""initial.py -- generated/delta_initial.{c,h}: the consistent initial state at rest (thesis 4.2,
task "Initial", at any rest pose): the reaction forces from the static equilibrium
Phi_p^T lambda = G_p and the holding torques G_th - Phi_th lambda, G = dV/dq. The plate
centre comes from the closed-form kinematics polished by delta_dynmodel2_project (the driver). Torques arm side."""
import functools

from . import dae
from .dae import DDTHETA, DDPLATE, DTHETA, DPLATE
from .emit_c import Function, Output, file_pair
from .model import NC

TITLE = "delta_initial"
PURPOSE = [
    "Initial: reaction forces and holding torques of the robot at rest at (theta, p).",
    "Inputs: theta, a consistent plate centre p. Outputs: lambda [N/m], arm-side",
    "torques. State: none (with dp = 0 the caller's state is then consistent).",
]


@functools.lru_cache(maxsize=None)
def fn_rest():
    _, phi_p, phi_th, _, _ = dae.constraint_blocks()
    f, _ = dae.lagrange_blocks()
    rest = {s: 0 for s in tuple(DTHETA) + tuple(DPLATE) + tuple(DDTHETA) + tuple(DDPLATE)}
    G = [e.xreplace(rest) for e in f]
    lam = dae.solve3(phi_p.T, G[4:7])
    tau_arm = [G[i] - (phi_th[i] * lam[i] if i < NC else 0) for i in range(4)]
    return Function(
        "delta_initial_rest", "static equilibrium: reaction forces and holding torques",
        [dae.arg_theta(), dae.arg_p()],
        [Output("lambda", lam, "reaction forces [N/m]"),
         Output("tau_arm", tau_arm, "arm-side holding torques [N m]"),
         dae.sigma_measure()],
        checks=dae.CHECKS)


FUNCTIONS = [fn_rest]


FILES = file_pair(TITLE, PURPOSE, FUNCTIONS, "DELTA_INITIAL_H")
