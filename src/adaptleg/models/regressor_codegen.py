"""The Slotine–Li regressor of a URDF leg generated to C and compiled: no Python per call.

Why CasADi: Pinocchio's PyPI wheel has no CasADi or CppAD bindings, and sympy's expressions of a
6-joint tree grow past what it simplifies in reasonable time; CasADi's SX graph of a recursive
Newton–Euler pass, differentiated with respect to the inertial parameters, keeps the shared
subexpressions and writes allocation-free C (the firmware can use the same file).

The pass (fixed base, revolute joints; gravity as an upward acceleration of the base), per joint
i with parent λ(i), axis s_i, placement (R_i, p_i) at q = 0 and X_i its motion transform:

    v_i = X_i v_λ + s_i q̇_i,   a_i = X_i a_λ + s_i q̈_i + v_i × s_i q̇_i,
    f_i = I_i a_i + v_i ×* I_i v_i + Σ_children X_cᵀ f_c,   τ_i = s_iᵀ f_i,

with I_i the spatial inertia of π_i = [m, m·c, I_o] (Pinocchio's order). τ is linear in π, so
R(q, v, a) = ∂τ/∂π exactly, and Y = R(q, 0, q̈_r) + [R(q, q̇ + q̇_r, 0) − R(q, q̇ − q̇_r, 0)]/4
as in ``slotine_li_regressor``. Generated files are cached by a hash of the model's joint tree
and inertias' layout (``ADAPTLEG_CACHE``, default ~/.cache/adaptleg).
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

from adaptleg.errors import AdaptLegError

AXES = {"JointModelRX": (1.0, 0.0, 0.0), "JointModelRY": (0.0, 1.0, 0.0),
        "JointModelRZ": (0.0, 0.0, 1.0)}  # fmt: skip
GENERATOR_VERSION = 1  # part of the cache key: a change of the generated code rebuilds


def casadi():
    try:
        import casadi as ca  # pyright: ignore[reportMissingImports]
    except ImportError:
        raise AdaptLegError(
            "generated regressors need CasADi: pip install 'adaptleg[urdf]'") from None
    return ca


def _axis(joint) -> tuple[float, float, float]:
    name = joint.shortname()
    if name in AXES:
        return AXES[name]
    if name == "JointModelRevoluteUnaligned":
        return tuple(float(x) for x in joint.extract().axis)  # type: ignore[return-value]
    raise AdaptLegError(f"joint type {name}: the generated regressor has revolute joints only")


def _rotation(ca, axis, angle):
    """Rodrigues' rotation about a unit axis by a symbolic angle."""
    k = ca.DM(axis)
    skew = ca.skew(k)
    return ca.DM.eye(3) + ca.sin(angle) * skew + (1 - ca.cos(angle)) * ca.mtimes(skew, skew)


def _torques(ca, leg, q, v, a, pi):
    """τ(q, v, a, π) of the recursive Newton–Euler pass above, CasADi SX."""
    model = leg.model
    n = leg.n
    gravity = -ca.DM(np.asarray(model.gravity.linear))
    omega = [ca.SX.zeros(3)] * (n + 1)
    velocity = [ca.SX.zeros(3)] * (n + 1)
    alpha = [ca.SX.zeros(3)] * (n + 1)
    accel = [ca.SX(gravity)] + [ca.SX.zeros(3)] * n
    rotations, offsets, forces, moments, axes = [None] * (n + 1), [None] * (n + 1), [], [], []
    for i in range(1, n + 1):
        parent = model.parents[i]
        s = ca.DM(_axis(model.joints[i]))
        axes.append(s)
        placement = model.jointPlacements[i]
        rotation = ca.mtimes(ca.DM(placement.rotation), _rotation(ca, _axis(model.joints[i]),
                                                                   q[i - 1]))  # fmt: skip
        p = ca.DM(placement.translation)
        rt = rotation.T
        rotations[i], offsets[i] = rotation, p
        w_p, v_p = omega[parent], velocity[parent]
        omega[i] = ca.mtimes(rt, w_p) + s * v[i - 1]
        velocity[i] = ca.mtimes(rt, v_p + ca.cross(w_p, p))
        al_p, ac_p = alpha[parent], accel[parent]
        # spatial acceleration: X a_λ + s q̈ + v × s q̇ (motion cross product)
        al_x = ca.mtimes(rt, al_p)
        ac_x = ca.mtimes(rt, ac_p + ca.cross(al_p, p))
        alpha[i] = al_x + s * a[i - 1] + ca.cross(omega[i], s * v[i - 1])
        accel[i] = ac_x + ca.cross(velocity[i], s * v[i - 1])
        m, h = pi[10 * (i - 1)], pi[10 * (i - 1) + 1: 10 * (i - 1) + 4]
        ixx, ixy, iyy, ixz, iyz, izz = (pi[10 * (i - 1) + k] for k in range(4, 10))
        inertia = ca.vertcat(ca.horzcat(ixx, ixy, ixz), ca.horzcat(ixy, iyy, iyz),
                             ca.horzcat(ixz, iyz, izz))  # fmt: skip
        w, lin = omega[i], velocity[i]
        n_i = ca.mtimes(inertia, alpha[i]) + ca.cross(h, accel[i])
        f_i = m * accel[i] - ca.cross(h, alpha[i])
        momentum_n = ca.mtimes(inertia, w) + ca.cross(h, lin)
        momentum_f = m * lin - ca.cross(h, w)
        n_i += ca.cross(w, momentum_n) + ca.cross(lin, momentum_f)
        f_i += ca.cross(w, momentum_f)
        moments.append(n_i)
        forces.append(f_i)
    tau = [None] * n
    for i in range(n, 0, -1):
        tau[i - 1] = ca.dot(axes[i - 1], moments[i - 1])
        parent = model.parents[i]
        if parent > 0:
            r, p = rotations[i], offsets[i]
            f_parent = ca.mtimes(r, forces[i - 1])
            forces[parent - 1] += f_parent
            moments[parent - 1] += ca.mtimes(r, moments[i - 1]) + ca.cross(p, f_parent)
    return ca.vertcat(*tau)


def slotine_li_function(leg):
    """CasADi Function Y(q, q̇, q̇_r, q̈_r), dense n × 10·bodies."""
    ca = casadi()
    n, p = leg.n, 10 * leg.body_count
    q, dq, dqr, ddqr = (ca.SX.sym(name, n) for name in ("q", "dq", "dqr", "ddqr"))
    pi = ca.SX.sym("pi", p)
    zero = ca.SX.zeros(n)
    tau = (_torques(ca, leg, q, zero, ddqr, pi)
           + 0.25 * (_torques(ca, leg, q, dq + dqr, zero, pi)
                     - _torques(ca, leg, q, dq - dqr, zero, pi)))  # fmt: skip
    y = ca.densify(ca.jacobian(tau, pi))
    return ca.Function("adaptleg_slotine_li", [q, dq, dqr, ddqr], [y])


def model_key(leg) -> str:
    """A hash of what the generated code depends on: the joint tree, axes, placements, gravity."""
    model = leg.model
    digest = hashlib.sha256(f"v{GENERATOR_VERSION}".encode())
    for i in range(1, model.njoints):
        digest.update(model.joints[i].shortname().encode())
        digest.update(np.int64(model.parents[i]).tobytes())
        digest.update(np.asarray(model.jointPlacements[i].homogeneous).tobytes())
    digest.update(np.asarray(model.gravity.linear).tobytes())
    return digest.hexdigest()[:16]


def cache_directory() -> Path:
    root = os.environ.get("ADAPTLEG_CACHE") or Path.home() / ".cache" / "adaptleg"
    return Path(root) / "regressors"


WRAPPER = """
/* adaptleg: one call with plain arrays around CasADi's generated function (static work). */
#include "{name}.h"
static casadi_real w[{w}];
static casadi_int iw[{iw} + 1];
void adaptleg_regressor(const double *q, const double *dq, const double *dqr,
                        const double *ddqr, double *y) {{
    const casadi_real *arg[4] = {{q, dq, dqr, ddqr}};
    casadi_real *res[1] = {{y}};
    adaptleg_slotine_li(arg, res, iw, w, 0);
}}
"""


def generated_regressor_library(leg) -> Path:
    """The compiled regressor of ``leg`` (generated and built once per model, then cached)."""
    ca = casadi()
    directory = cache_directory() / model_key(leg)
    library = directory / "libregressor.so"
    if library.exists():
        return library
    compiler = shutil.which(os.environ.get("CC", "cc"))
    if compiler is None:
        raise AdaptLegError("compiling a generated regressor needs a C compiler "
                            "(Debian: build-essential)")  # fmt: skip
    partial = directory.with_name(directory.name + f".partial-{os.getpid()}")
    partial.mkdir(parents=True, exist_ok=True)
    function = slotine_li_function(leg)
    generator = ca.CodeGenerator("adaptleg_slotine_li.c", {"with_header": True})
    generator.add(function)
    generator.generate(str(partial) + "/")
    iw, w = function.sz_iw(), function.sz_w()
    (partial / "wrapper.c").write_text(WRAPPER.format(name="adaptleg_slotine_li", w=w, iw=iw))
    result = subprocess.run([compiler, "-O2", "-shared", "-fPIC", "-o", "libregressor.so",
                             "adaptleg_slotine_li.c", "wrapper.c", "-lm"], cwd=partial,
                            capture_output=True, text=True)  # fmt: skip
    if result.returncode != 0:
        shutil.rmtree(partial, ignore_errors=True)
        last = (result.stderr.strip().splitlines() or ["(no output)"])[-1]
        raise AdaptLegError(f"the generated regressor did not compile: {last}")
    try:
        partial.rename(directory)  # atomic: a concurrent build's result is as good
    except OSError:
        shutil.rmtree(partial, ignore_errors=True)
    return library


class CompiledRegressor:
    """Y(q, q̇, q̇_r, q̈_r) of a leg through its generated C: ``__call__`` from Python, and
    ``function`` (a ctypes function of five ``double *``, as addresses) for compiled loops —
    numba calls it with ``array.ctypes.data`` — writing Y column-major (CasADi's layout)."""

    def __init__(self, leg) -> None:
        self.n, self.columns = leg.n, 10 * leg.body_count
        self.library_path = generated_regressor_library(leg)
        self._library = ctypes.CDLL(str(self.library_path))
        self.function = self._library.adaptleg_regressor
        self.function.argtypes = [ctypes.c_void_p] * 5
        self.function.restype = None
        self._inputs = np.zeros((4, self.n))
        self._out = np.zeros(self.n * self.columns)
        self._addresses = [row.ctypes.data for row in self._inputs] + [self._out.ctypes.data]

    def __call__(self, q, dq, dqr, ddqr) -> np.ndarray:
        """Y, shape (n, 10·bodies) (a new array)."""
        self._inputs[:] = (q, dq, dqr, ddqr)
        self.function(*self._addresses)
        return self._out.reshape(self.columns, self.n).T.copy()
