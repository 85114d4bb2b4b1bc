"""exact.py -- the exact model in one generated kernel (thesis future work 12.3): from
theta, dtheta, ddtheta to the arm-side torques with no integration. Closed-form forward
kinematics (the trilateration of robot/kinematics.c), the plate rates exactly from the
velocity and acceleration constraints, Lagrange's equations in q, and the constraint forces
eliminated through the plate rows. The sines and cosines of the axis angles are taken once.
delta_exact_inverse_at is the same formula from a known plate state (the caller's cos/sin of
the angles, p, pd, pdd): the same stages with the trig, forward kinematics and plate-rate
solve left out (_Lift's given)."""
import sympy as sp

from . import dependents, dynamics, model
from .emit_c import Arg, Function, Output, copysign
from .model import NC, q, qd, qdd
from .params import P
from .status import row_norms, singular_check


def _syms(prefix, n):
    return [sp.Symbol("%s%d" % (prefix, k), real=True) for k in range(n)]


SN, CS = _syms("sn", 4), _syms("cs", 4)
PX, PD, PDD = _syms("px", 3), _syms("pd", 3), _syms("pdd", 3)


def _trig_stage():
    return [(SN[i], sp.sin(q[i])) for i in range(4)] + [(CS[i], sp.cos(q[i])) for i in range(4)]


def _on_trig(expr):
    """expr with sin/cos of the axis angles replaced by the trig stage's symbols."""
    rep = {}
    for i in range(4):
        rep[sp.sin(q[i])] = SN[i]
        rep[sp.cos(q[i])] = CS[i]
    return sp.sympify(expr).xreplace(rep)


def _fk_stages():
    """kin_forward in steps: virtual elbows C_i (moved inward by R_B so the three forearm
    spheres meet at p), the plane frame of the centres, the radical-line point, the lower
    of the two intersections. Returns the stages and the check quantities (h2, d, n)."""
    st = []
    cen = []
    for i in range(NC):
        ca, sa = model.arm_alpha_cs(i)
        rho = P["RAD"] - P["lmitt"] + P["l4"] * CS[i] - P["l4r"] * SN[i]
        ey = -P["l4"] * SN[i] - P["l4r"] * CS[i]
        c = _syms("fkc%d_" % i, 3)
        st.append(list(zip(c, [rho * sa, ey, rho * ca])))
        cen.append(sp.Matrix(c))
    d, n, ii, jj = sp.symbols("fk_d fk_n fk_i fk_j", real=True)
    ex, ey_, ez = sp.Matrix(_syms("fk_ex", 3)), sp.Matrix(_syms("fk_ey", 3)), sp.Matrix(_syms("fk_ez", 3))
    a = cen[1] - cen[0]
    t = cen[2] - cen[0]
    st.append([(d, sp.sqrt(a.dot(a)))])
    st.append(list(zip(ex, a / d)) + [(ii, (a / d).dot(t))])
    e2 = t - ii * ex
    st.append([(n, sp.sqrt(e2.dot(e2)))])
    st.append(list(zip(ey_, e2 / n)))
    st.append([(jj, ey_.dot(t))] + list(zip(ez, ex.cross(ey_))))
    xx, yy, h2, h = sp.symbols("fk_x fk_y fk_h2 fk_h", real=True)
    st.append([(xx, d / 2), (yy, (ii ** 2 + jj ** 2 - 2 * ii * d / 2) / (2 * jj))])
    st.append([(h2, P["l3"] ** 2 - xx ** 2 - yy ** 2)])
    # the lower root: +h ez when ez points down, else -h ez (kin_forward's choice)
    st.append([(h, -copysign(sp.sqrt(sp.Max(h2, 0)), ez[1]))])
    base = cen[0] + xx * ex + yy * ey_
    st.append(list(zip(PX, base + h * ez)))
    return st, (h2, d, n)


def _plate_rates(fi, ft, x, g=None):
    """-dPhi/dp^-1 (dPhi/dtheta o x + g)."""
    v = [ft[i] * x[i] + (g[i] if g else 0) for i in range(3)]
    return [-(fi[3 * i] * v[0] + fi[3 * i + 1] * v[1] + fi[3 * i + 2] * v[2]) for i in range(3)]


# What an exact kernel is given, in order: each level adds to the one before. "theta": the
# angles only (trig, forward kinematics, plate rates computed); "cs": cos/sin of the angles;
# "p": also the plate centre; "rates": also its velocity and acceleration.
LEVELS = ("theta", "cs", "p", "rates")


class _Lift:
    """The stages shared by the exact kernels: trig once, forward kinematics, constraint
    blocks, the inverse of dPhi/dp, exact plate velocity and acceleration, the dependents.
    With at_rest_accel the axis accelerations are zero (the bias of the theta model).
    given (LEVELS): what the caller passes instead, whose stages are left out; the
    symbols SN, CS, PX, PD, PDD are then the kernel's inputs."""

    def __init__(self, at_rest_accel=False, given="theta"):
        has = LEVELS.index(given)
        self.stages = [] if has >= 1 else [_trig_stage()]
        self.fk_checks = None
        if has < 2:
            fk, self.fk_checks = _fk_stages()
            self.stages += fk
        on_p = {q[4]: PX[0], q[5]: PX[1], q[6]: PX[2]}
        rates = {qd[4]: PD[0], qd[5]: PD[1], qd[6]: PD[2],
                 qdd[4]: PDD[0], qdd[5]: PDD[1], qdd[6]: PDD[2]}
        if at_rest_accel:
            rates.update({qdd[i]: 0 for i in range(4)})
        self._on_p, self._rates = on_p, rates
        phi, phi_q, gamma = dynamics.constraint_terms()
        self.ft, fp = _syms("ft", 3), _syms("fp", 9)
        self.fp = fp
        self.stages.append([(self.ft[i], self.sub(phi_q[i, i])) for i in range(3)] +
                           [(fp[3 * i + j], self.sub(phi_q[i, 4 + j]))
                            for i in range(3) for j in range(3)])
        self.det, self.fi = sp.Symbol("det", real=True), _syms("fi", 9)
        adj = sp.Matrix(3, 3, fp).adjugate()
        self.stages.append([(self.det, sp.Matrix(3, 3, fp).det(method="berkowitz").expand())])
        self.stages.append([(self.fi[k], adj[k] / self.det) for k in range(9)])
        if has >= 3:
            return
        self.stages.append(list(zip(PD, _plate_rates(self.fi, self.ft, qd[:3]))))
        g = _syms("gam", 3)
        self.stages.append([(g[i], self.sub(gamma[i])) for i in range(3)])
        dd = [0, 0, 0] if at_rest_accel else qdd[:3]
        self.stages.append(list(zip(PDD, _plate_rates(self.fi, self.ft, dd, g))))

    def sub(self, e):
        """e on the lifted state: trig symbols, plate position and rates."""
        out = _on_trig(sp.sympify(e).xreplace(self._on_p)).xreplace(self._rates)
        left = out.free_symbols & set(q)
        assert not left, "angles left outside sin/cos: %s" % left
        return out

    def add_dependents(self):
        self.stages.append(dependents.stage(self.sub))

    def measures(self):
        """The status-only outputs: h2, the elbow triangle's side and height (when forward
        kinematics is part of the kernel), sigma."""
        rows = row_norms(sp.Matrix(3, 3, self.fp))
        sigma = [Output("sigma", [self.det / (rows[0] * rows[1] * rows[2])], kind="measure")]
        if self.fk_checks is None:
            return sigma
        h2, d, n = self.fk_checks
        return [Output("reach2", [h2], kind="measure"), Output("tri_side", [d], kind="measure"),
                Output("tri_height", [n], kind="measure")] + sigma


# In this order: no elbow plane (or a NaN there), no meeting point, a singular Phi_p. The
# caller checks the 4th-axis shaft range on p between UNREACHABLE and SINGULAR.
CHECKS = [("!(tri_side >= DELTA_DEGENERATE_M) || !(tri_height >= DELTA_DEGENERATE_M)",
           "isfinite(tri_side) && isfinite(tri_height) ? DELTA_DEGENERATE : DELTA_NOT_FINITE"),
          ("reach2 < 0.0", "DELTA_UNREACHABLE"),
          singular_check()]
CHECK_NOTE = ["Outputs are finite only when it returns DELTA_OK. Forward kinematics as",
              "kin_forward (robot/kinematics.c), same root; sigma the Hadamard ratio of Phi_p."]


def _theta_args(with_ddtheta):
    args = [Arg("theta", "const double theta[4]", q[:4], "[4] axis angles [rad]"),
            Arg("dtheta", "const double dtheta[4]", qd[:4], "[4] their rates [rad/s]")]
    if with_ddtheta:
        args.append(Arg("ddtheta", "const double ddtheta[4]", qdd[:4],
                        "[4] accelerations [rad/s^2]"))
    return args


def _inverse_dynamics(lift):
    """The stages after the lift: r = M qdd + h on the lifted state, lambda from the plate
    rows (dPhi/dp^T lambda = r_p), tau_arm = r_theta - dPhi/dth lambda. Returns (tau, lambda)."""
    res = dynamics.residual(True, keep_dependents=True)
    lift.add_dependents()
    r = _syms("res", 7)
    lift.stages.append([(r[k], lift.sub(e)) for k, e in enumerate(res)])
    fi, ft = lift.fi, lift.ft
    lam = _syms("lambda", 3)
    lift.stages.append([(lam[i], fi[i] * r[4] + fi[3 + i] * r[5] + fi[6 + i] * r[6])
                        for i in range(3)])
    tau = [r[i] - ft[i] * lam[i] for i in range(3)] + [r[3]]
    return tau, lam


TAU_OUT = "arm-side torques r_i (tau_m,i - tau_f,i) [N m]"
LAMBDA_OUT = "multipliers of Phi_i [N/m]: M qdd + h = Q + Phi_q^T lambda"


def _plate_outputs(given):
    """The plate state a kernel computes (what it is not given), as outputs."""
    has = LEVELS.index(given)
    out = []
    if has < 2:
        out.append(Output("p", list(PX), "plate centre [m] (forward kinematics, lower root)"))
    if has < 3:
        out += [Output("pd", list(PD), "plate velocity [m/s]"),
                Output("pdd", list(PDD), "plate acceleration [m/s^2]")]
    return out


def exact_function():
    lift = _Lift()
    tau, lam = _inverse_dynamics(lift)
    return Function(
        "delta_exact_inverse", "exact inverse dynamics, arm side (no integration)",
        _theta_args(True),
        [Output("tau_arm", tau, TAU_OUT), Output("lambda", list(lam), LAMBDA_OUT)]
        + _plate_outputs("theta") + lift.measures(),
        CHECK_NOTE, lift.stages, CHECKS)


# With p given there is no forward kinematics to fail: a NaN sigma (a non-finite parameter
# or an overflow) is DELTA_NOT_FINITE, then the singularity check.
AT_CHECKS = [("!isfinite(sigma)", "DELTA_NOT_FINITE"), singular_check()]
AT_NOTE = ["Outputs are finite only when it returns DELTA_OK. The caller guarantees",
           "c = cos theta, s = sin theta, and p, pd, pdd the plate state of (theta, dtheta,",
           "ddtheta) (the closure and its rates hold to rounding): nothing here checks that.",
           "Same formula as delta_exact_inverse after its lift; sigma as there."]


def _at_args(given):
    has = LEVELS.index(given)
    args = [Arg("c", "const double c[4]", tuple(CS), "[4] cos of the axis angles"),
            Arg("s", "const double s[4]", tuple(SN), "[4] sin of the axis angles")]
    args += _theta_args(True)[1:]
    if has >= 2:
        args.append(Arg("p", "const double p[3]", tuple(PX), "[3] plate centre [m]"))
    if has >= 3:
        args += [Arg("pd", "const double pd[3]", tuple(PD), "[3] plate velocity [m/s]"),
                 Arg("pdd", "const double pdd[3]", tuple(PDD),
                     "[3] plate acceleration [m/s^2]")]
    return args


def exact_at_function(given="rates"):
    """delta_exact_inverse from a known plate state: the caller's cos/sin of the angles and
    (from the level given on) p, pd, pdd, so those stages are left out."""
    lift = _Lift(given=given)
    tau, lam = _inverse_dynamics(lift)
    has_p = LEVELS.index(given) >= 2
    fn = Function(
        "delta_exact_inverse_at", "exact inverse dynamics, arm side, at a known plate state",
        _at_args(given),
        [Output("tau_arm", tau, TAU_OUT), Output("lambda", list(lam), LAMBDA_OUT)]
        + _plate_outputs(given) + lift.measures(),
        AT_NOTE if has_p else CHECK_NOTE, lift.stages, AT_CHECKS if has_p else CHECKS)
    fn.joint_cse = True  # called every moving class-#1 cycle: 13 % fewer instructions
    return fn


def theta_model_function():
    """M_theta = T^T M T, b = T^T (M qdd0 + h) with T = dq/dtheta = [I4; dp/dtheta], qdd0
    the acceleration of q at ddtheta = 0 (only the plate's, pdd, is not zero) and h the
    bias (residual at qdd = 0): the reduced model the plant integrates. TM = T^T M is one
    stage, so M_theta = TM T and b = TM[:, plate] pdd + T^T h reuse it, and the residual
    is not expanded a second time for its mass-matrix part (res is linear in qdd)."""
    lift = _Lift(at_rest_accel=True)
    M = dynamics.mass_matrix(keep_dependents=True)
    h = dynamics.residual(False, keep_dependents=True)
    lift.add_dependents()
    ms = {}
    steps = []
    for i in range(7):
        for j in range(i, 7):
            ms[i, j] = ms[j, i] = sp.Symbol("m%d%d" % (i, j), real=True)
            steps.append((ms[i, j], lift.sub(M[i, j])))
    lift.stages.append(steps)
    hs = _syms("h", 7)
    lift.stages.append([(hs[k], lift.sub(e)) for k, e in enumerate(h)])
    # dp/dtheta_j = -dPhi/dp^-1 e_j dPhi_j/dth_j (axis 4 moves no plate)
    jac = _syms("jp", 9)
    lift.stages.append([(jac[3 * i + j], -lift.fi[3 * i + j] * lift.ft[j])
                        for i in range(3) for j in range(3)])
    T = sp.zeros(7, 4)
    for i in range(4):
        T[i, i] = 1
    for i in range(3):
        for j in range(3):
            T[4 + i, j] = jac[3 * i + j]
    Msym = sp.Matrix(7, 7, lambda i, j: ms[i, j])
    tm = _syms("tm", 28)
    TMe = T.T * Msym
    lift.stages.append([(tm[7 * i + k], TMe[i, k]) for i in range(4) for k in range(7)])
    TM = sp.Matrix(4, 7, tm)
    Mth = TM * T
    b = TM[:, 4:7] * sp.Matrix(PDD) + T.T * sp.Matrix(hs)
    fn = Function(
        "delta_theta_model", "reduced model in theta: M_theta(theta), b(theta, dtheta)",
        _theta_args(False),
        [Output("M_theta", list(Mth), "row-major 4x4, arm side [kg m^2]"),
         Output("b", list(b), "bias [N m]: M_theta ddtheta + b = tau_arm"),
         Output("p", list(PX), "plate centre [m] (forward kinematics, lower root)")]
        + lift.measures(), CHECK_NOTE, lift.stages, CHECKS)
    fn.joint_cse = True  # called 24 times a bus cycle by the plant
    return fn
