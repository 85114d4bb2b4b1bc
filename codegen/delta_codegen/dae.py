"""dae.py -- the kinematically driven DAE of the dynamic models, built from dynamics.py:
theta (th1..th4) are inputs, the plate centre p and its velocity the state, lambda the
reaction forces. Lagrange M(q) qdd + h = Q + Phi_q^T lambda splits into p rows (no applied
force: they fix lambda) and theta rows (they give the axis torques); the constraints enter
at acceleration level, Phi_p pdd = -Phi_th thdd - gamma (- 2 alpha Phidot - beta^2 Phi).
3x3 solves are written out by the adjugate (Cramer) so the C has no loops; every function
that solves through Phi_p returns DELTA_SINGULAR when its Hadamard ratio sigma is below
DELTA_SINGULAR_EPS (status.py). Torques are arm side, as Q in Lagrange's equations."""
import functools

import sympy as sp

from . import dynamics
from .emit_c import Arg, Output
from .status import det3, singularity, singular_check
from .model import NC, q, qd, qdd

THETA, DTHETA, DDTHETA = q[:4], qd[:4], qdd[:4]
PLATE, DPLATE, DDPLATE = q[4:], qd[4:], qdd[4:]

# Run-time configuration symbols: Euler step and Baumgarte coefficients.
H, ALPHA, BETA = sp.symbols("h alpha beta", positive=True)


@functools.lru_cache(maxsize=None)
def constraint_blocks():
    """Phi (3), Phi_p (3x3), diag of Phi_th (3), Phidot = Phi_q qd (3), gamma (3)."""
    phi, phi_q, gamma = dynamics.constraint_terms()
    phi_p = phi_q[:, 4:7]
    phi_th = [phi_q[i, i] for i in range(NC)]
    phidot = list(phi_q * sp.Matrix(qd))
    return phi, phi_p, phi_th, phidot, gamma


@functools.lru_cache(maxsize=None)
def lagrange_blocks():
    """f = M(:, theta) thdd + h (7, all of M qdd + h but the pdd part) and M(:, p) (7x3)."""
    r = dynamics.residual(True)
    f = [e.xreplace({s: 0 for s in DDPLATE}) for e in r]
    M = dynamics.mass_matrix()
    return f, M[:, 4:7]


def solve3(A, b):
    """x = A^-1 b by the adjugate."""
    adj = sp.Matrix(3, 3, lambda i, j: (-1) ** (i + j) * A.minor(j, i))
    inv_det = 1 / det3(A)
    return [e * inv_det for e in adj * sp.Matrix(b)]


def sigma_measure():
    """The singularity measure of Phi_p as a status-only output, and its check."""
    _, phi_p, _, _, _ = constraint_blocks()
    return Output("sigma", [singularity(phi_p)], "Hadamard ratio of Phi_p", kind="measure")


CHECKS = [singular_check()]


def norm(v):
    return sp.sqrt(sum(e ** 2 for e in v))


def plate_acceleration(alpha=0, beta=0):
    """pdd from the acceleration-level constraints with Baumgarte terms."""
    phi, phi_p, phi_th, phidot, gamma = constraint_blocks()
    rhs = [-phi_th[i] * DDTHETA[i] - gamma[i] - 2 * alpha * phidot[i] - beta ** 2 * phi[i]
           for i in range(NC)]
    return solve3(phi_p, rhs)


def reactions_and_torques(pdd):
    """lambda from the p rows, arm-side torques from the theta rows, for a given pdd."""
    _, phi_p, phi_th, _, _ = constraint_blocks()
    f, Mp = lagrange_blocks()
    r = [f[i] + sum(Mp[i, j] * pdd[j] for j in range(3)) for i in range(7)]
    lam = solve3(phi_p.T, r[4:7])
    tau_arm = [r[i] - (phi_th[i] * lam[i] if i < NC else 0) for i in range(4)]
    return lam, tau_arm


def plate_velocity():
    """pd = J thd with J = -Phi_p^-1 diag(Phi_th) (th4 does not move the plate)."""
    _, phi_p, phi_th, _, _ = constraint_blocks()
    return solve3(phi_p, [-phi_th[i] * DTHETA[i] for i in range(NC)])


def jacobian_matrix():
    """J = dp/dth (3x3, columns th1..th3)."""
    _, phi_p, phi_th, _, _ = constraint_blocks()
    J = sp.zeros(3, 3)
    for j in range(3):
        col = solve3(phi_p, [-phi_th[i] if i == j else 0 for i in range(NC)])
        for i in range(3):
            J[i, j] = col[i]
    return J


# --- C arguments shared by the dynamic-model files ----------------------------------------

def _arg(name, n, symbols, doc):
    return Arg(name, "const double %s[%d]" % (name, n), tuple(symbols), doc)


def arg_theta():
    return _arg("theta", 4, THETA, " [4] axis angles th1..th4 [rad] (input)")


def arg_dtheta():
    return _arg("dtheta", 4, DTHETA, " [4] axis rates [rad/s] (input)")


def arg_ddtheta():
    return _arg("ddtheta", 4, DDTHETA, " [4] axis accelerations [rad/s^2] (input)")


def arg_p():
    return _arg("p", 3, PLATE, " [3] plate centre in {R} [m] (state)")


def arg_dp():
    return _arg("dp", 3, DPLATE, " [3] plate velocity [m/s] (state)")


def arg_cfg():
    return _arg("cfg", 3, (H, ALPHA, BETA),
                " [3] (h [s] Euler step, alpha, beta [1/s] Baumgarte, 0 = off)")
