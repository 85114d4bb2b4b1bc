"""files.py -- the list of generated files of the 7-coordinate model (delta_model.h): for
each, the functions it holds, their C signatures and the words of their header comments.
generate.py walks FILES in order. Every function is called by robot/ (constraint,
constraint bias, exact inverse from theta and at a known plate state, theta model) or is the
tests' independent check of those (energy and power: the power balance and the virtual
work; codegen/README.md)."""
import functools

from . import dependents, dynamics, exact
from .emit_c import Arg, Function, Output, c_file, h_file
from .model import NC, NQ, q, qd, qdd

HEADER = "delta_model.h"

Q_DOC = "q[7]   (th1, th2, th3, th4 [rad], x, y, z [m]): axis angles, plate centre p"
QD_DOC = "qd[7]  dq/dt [rad/s, m/s]"
QDD_DOC = "qdd[7] d2q/dt2 [rad/s^2, m/s^2]"


def _q():
    return Arg("q", "const double q[7]", q, Q_DOC)


def _qd():
    return Arg("qd", "const double qd[7]", qd, QD_DOC)


def _qdd():
    return Arg("qdd", "const double qdd[7]", qdd, QDD_DOC)


@functools.lru_cache(maxsize=None)
def _energy():
    return dynamics.energy(keep_dependents=True)


@functools.lru_cache(maxsize=None)
def fn_energy():
    T, V = _energy()
    return Function("delta_energy", "kinetic and potential energy",
                    [_q(), _qd()], [Output("E", [T, V], "(T, V) [J], V = 0 at y = 0")],
                    [], [dependents.stage()])


@functools.lru_cache(maxsize=None)
def fn_power():
    T, V = _energy()
    return Function("delta_power", "dE/dt of E = T + V, by exact differentiation",
                    [_q(), _qd(), _qdd()],
                    [Output("dE", [dynamics.power(T, V, keep_dependents=True)], "[W]",
                            kind="scalar")],
                    ["Equals the power of the applied forces on a consistent trajectory."],
                    [dependents.stage()])


@functools.lru_cache(maxsize=None)
def fn_constraint():
    phi, phi_q, _ = dynamics.constraint_terms()
    return Function("delta_constraint", "closure constraints and their Jacobian",
                    [_q()], [Output("phi", phi, "Phi_i = |B_i - E_i|^2 - l3^2 [m^2]"),
                             Output("phi_q", list(phi_q), "row-major 3x7 dPhi/dq")])


@functools.lru_cache(maxsize=None)
def fn_constraint_bias():
    _, _, gamma = dynamics.constraint_terms()
    return Function("delta_constraint_bias", "acceleration term of the constraints",
                    [_q(), _qd()], [Output("gamma", gamma, "(Phi_q qd)_q qd [m^2/s^2]")],
                    ["Acceleration level: Phi_q qdd + gamma = 0."])


@functools.lru_cache(maxsize=None)
def fn_exact():
    return exact.exact_function()


@functools.lru_cache(maxsize=None)
def fn_exact_at():
    return exact.exact_at_function("rates")


@functools.lru_cache(maxsize=None)
def fn_theta_model():
    return exact.theta_model_function()


def _header():
    fns = [fn() for fn in FUNCTIONS]
    return h_file(HEADER, ["the generated dynamic model of the Delta robot (shared/MODEL.md).",
                           "Redundant coordinates q = (th1, th2, th3, th4, x, y, z); gravity "
                           "9.81 m/s^2 along -y.",
                           "Lagrange: M(q) qdd + h(q, qd) = Q + Phi_q^T lambda, Phi(q) = 0, "
                           "Q = (arm-side axis torques, 0, 0, 0)."],
                  fns, [("DELTA_NQ", NQ, "redundant coordinates"),
                        ("DELTA_NC", NC, "closure constraints")], "DELTA_MODEL_H")


def _file(title, purpose, fns):
    return lambda: c_file(title, purpose, [f() for f in fns], HEADER)


FUNCTIONS = [fn_energy, fn_power, fn_constraint, fn_constraint_bias, fn_exact, fn_exact_at,
             fn_theta_model]

FILES = [
    (HEADER, _header),
    ("delta_energy.c", _file("delta_energy.c", ["energy and its exact rate."],
                           [fn_energy, fn_power])),
    ("delta_constraint.c", _file("delta_constraint.c", ["closure constraints of the three arms."],
                               [fn_constraint, fn_constraint_bias])),
    ("delta_exact.c", _file("delta_exact.c", ["the exact model: closed-form inverse dynamics.",
                                          "Forward kinematics, exact plate rates, Lagrange "
                                          "in q, constraint forces eliminated.",
                                          "delta_exact_inverse_at: the same from a known "
                                          "plate state (no trig, no forward kinematics)."],
                          [fn_exact, fn_exact_at])),
    ("delta_theta_model.c", _file("delta_theta_model.c", ["the reduced model in theta for the plant.",
                                                      "M_theta(theta) ddtheta + b(theta, dtheta) "
                                                      "= tau_arm, constraints eliminated."],
                                [fn_theta_model])),
]
