"""dynmodel1.py -- generated/delta_dynmodel1.{c,h}: Dynamic model 1 (thesis "NeWmoving"), the
kinematically driven index-reduced DAE of dae.py: one explicit Euler step of the plate
state (p, pd) with the reaction forces and motor torques of the current state, and the
same DAE in residual form for the SUNDIALS IDA reference (robot/ida_reference.c). Torques arm side; statuses of status.py."""
import functools

import sympy as sp

from . import dae
from .dae import ALPHA, BETA, DDPLATE, DPLATE, H, PLATE
from .emit_c import Arg, Function, Output, file_pair
from .model import NC

TITLE = "delta_dynmodel1"
PURPOSE = [
    "Dynamic model 1 (thesis \"NeWmoving\"): the kinematically driven DAE in q = (theta, p).",
    "Inputs u: theta, dtheta, ddtheta of the four axes (prescribed by the path).",
    "State x (integrated): the plate centre p[3] and its velocity dp[3] in {R}, as the",
    "thesis appendix 14.2 lists its passive joint angles; algebraic: lambda[3], the",
    "multipliers of Phi_i = |B_i - E_i|^2 - l3^2 (N/m; forearm force 2 lambda_i l3).",
    "Outputs y: the four arm-side torques, lambda, |Phi|. The caller (robot/dynmodel.c)",
    "keeps the state, turns the status and |Phi| into the step's status and converts",
    "the torques to the motor side (robot/dynamics.c, dyn_motor_torques).",
]


@functools.lru_cache(maxsize=None)
def fn_step():
    phi, _, _, _, _ = dae.constraint_blocks()
    ddp = dae.plate_acceleration(ALPHA, BETA)
    lam, tau_arm = dae.reactions_and_torques(ddp)
    x_next = [PLATE[i] + H * DPLATE[i] for i in range(3)]
    x_next += [DPLATE[i] + H * ddp[i] for i in range(3)]
    return Function(
        "delta_dynmodel1_step", "one explicit Euler step of the index-reduced DAE",
        [dae.arg_theta(), dae.arg_dtheta(), dae.arg_ddtheta(), dae.arg_p(), dae.arg_dp(),
         dae.arg_cfg()],
        [Output("x_next", x_next, "(p + h dp, dp + h ddp): the state of the next cycle"),
         Output("ddp", ddp, "plate acceleration [m/s^2] of Phi_p ddp = -Phi_th ddth - "
                            "gamma - 2 alpha Phidot - beta^2 Phi"),
         Output("lambda", lam, "reaction forces [N/m] from the p rows of Lagrange"),
         Output("tau_arm", tau_arm, "arm-side torques [N m] of axes 1..4 (Q of Lagrange)"),
         Output("phi_norm", [dae.norm(phi)], "|Phi| [m^2] (2-norm) at the state passed in",
                kind="scalar"),
         dae.sigma_measure()],
        ["Outputs belong to the state passed in; x_next to the next cycle."],
        checks=dae.CHECKS)


@functools.lru_cache(maxsize=None)
def fn_residual():
    phi, phi_p, phi_th, phidot, gamma = dae.constraint_blocks()
    f, Mp = dae.lagrange_blocks()
    lam = sp.symbols("lambda1:4", real=True)  # the unknowns, printed as lambda[0..2]
    F = []
    for i in range(3):
        F.append(f[4 + i] + sum(Mp[4 + i, j] * DDPLATE[j] for j in range(3))
                 - sum(phi_p[j, i] * lam[j] for j in range(NC)))
    for i in range(NC):
        F.append(phi_th[i] * dae.DDTHETA[i] + sum(phi_p[i, j] * DDPLATE[j] for j in range(3))
                 + gamma[i] + 2 * ALPHA * phidot[i] + BETA ** 2 * phi[i])
    return Function(
        "delta_dynmodel1_residual", "the same DAE in residual form F(t, y, y') = 0",
        [dae.arg_theta(), dae.arg_dtheta(), dae.arg_ddtheta(), dae.arg_p(), dae.arg_dp(),
         Arg("ddp", "const double ddp[3]", tuple(DDPLATE), " [3] plate acceleration"),
         Arg("lambda", "const double lambda[3]", lam, " [3] reaction forces [N/m]"),
         Arg("stab", "const double stab[2]", (ALPHA, BETA), " [2] (alpha, beta) [1/s]")],
        [Output("F", F, "p rows of Lagrange [N] (0..2), stabilised acceleration-level "
                        "constraints Phi_q qdd + gamma + 2 alpha Phidot + beta^2 Phi "
                        "[m^2/s^2] (3..5)")],
        ["For an implicit solver (IDA): y = (p, dp, lam), p' = dp is the caller's."])


FUNCTIONS = [fn_step, fn_residual]


FILES = file_pair(TITLE, PURPOSE, FUNCTIONS, "DELTA_DYNMODEL1_H")
