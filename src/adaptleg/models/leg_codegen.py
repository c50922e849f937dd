"""A URDF leg's kernels generated to C and compiled: its Slotine–Li regressor (for the law)
and its mass matrix and bias torques (for the plant), with no Python per call.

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
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np

from adaptleg.compiled import NativeFunction
from adaptleg.errors import AdaptLegError

AXES = {"JointModelRX": (1.0, 0.0, 0.0), "JointModelRY": (0.0, 1.0, 0.0),
        "JointModelRZ": (0.0, 0.0, 1.0)}  # fmt: skip
GENERATOR_VERSION = 3  # part of the cache key: a change of the generated code rebuilds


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


def _joint_transform(ca, model, i, angle):
    """(R, p) of joint i's frame in its parent's at the joint angle: the placement, then the
    rotation about the joint's axis."""
    placement = model.jointPlacements[i]
    rotation = ca.mtimes(ca.DM(placement.rotation), _rotation(ca, _axis(model.joints[i]), angle))
    return rotation, ca.DM(placement.translation)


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
        rotation, p = _joint_transform(ca, model, i, q[i - 1])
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


def strut_function(leg, struts):
    """CasADi Function (L(q), ∂L/∂q) of the struts (``strut_actuators.Strut``): each pivot's
    world position by the joints' transforms, L = ‖p_a − p_b‖ and its Jacobian — the Python
    ``StrutKinematics`` (through Pinocchio's frames) computes the same."""
    ca = casadi()
    model = leg.model
    q = ca.SX.sym("q", leg.n)
    rotations, positions = [ca.SX(ca.DM.eye(3))], [ca.SX.zeros(3)]
    for i in range(1, model.njoints):
        rotation, p = _joint_transform(ca, model, i, q[i - 1])
        parent = model.parents[i]
        rotations.append(ca.mtimes(rotations[parent], rotation))
        positions.append(positions[parent] + ca.mtimes(rotations[parent], p))

    def pivot(link: str, point):
        if not model.existBodyName(link):
            raise AdaptLegError(f"no link {link!r} in {leg.name}")
        frame = model.frames[model.getBodyId(link)]
        local = ca.DM(frame.placement.act(np.asarray(point, dtype=float)))
        j = frame.parentJoint
        return positions[j] + ca.mtimes(rotations[j], local)

    lengths = [ca.norm_2(pivot(s.link_a, s.point_a_m) - pivot(s.link_b, s.point_b_m))
               for s in struts]  # fmt: skip
    length = ca.vertcat(*lengths) if lengths else ca.SX.zeros(0)
    arms = ca.densify(ca.jacobian(length, q)) if lengths else ca.SX.zeros(0, leg.n)
    return ca.Function("adaptleg_struts_", [q], [length, arms])  # (its wrapper: no underscore)


def dynamics_function(leg):
    """CasADi Function (M(q; π), h(q, q̇; π)) of the same pass, for the plant:
    M = ∂τ/∂q̈ (τ is linear in q̈), h = τ(q, q̇, 0) = C(q, q̇)·q̇ + g(q), so that
    M·q̈ + h = τ (3.14), generalized; π is an input, so one build serves every variation."""
    ca = casadi()
    n, p = leg.n, 10 * leg.body_count
    q, dq, ddq = (ca.SX.sym(name, n) for name in ("q", "dq", "ddq"))
    pi = ca.SX.sym("pi", p)
    mass = ca.densify(ca.jacobian(_torques(ca, leg, q, ca.SX.zeros(n), ddq, pi), ddq))
    bias = _torques(ca, leg, q, dq, ca.SX.zeros(n), pi)
    return ca.Function("adaptleg_dynamics", [q, dq, pi], [mass, bias])


def model_key(leg, struts=()) -> str:
    """A hash of what the generated code depends on: the joint tree, axes, placements, gravity,
    and the struts' links and pivots (the URDF and its sidecar, as far as the code reads them)."""
    model = leg.model
    digest = hashlib.sha256(f"v{GENERATOR_VERSION}".encode())
    for strut in struts:
        digest.update(f"{strut.link_a}|{strut.link_b}".encode())
        digest.update(np.concatenate([strut.point_a_m, strut.point_b_m]).tobytes())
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
/* adaptleg: calls with plain arrays around CasADi's generated functions (static work: one
   thread per library, as in a compiled loop or on a board). casadi_real is double for the
   simulator, float for a board (adaptleg model --urdf FILE --emit-c DIR --float32). */
#include "adaptleg_leg.h"
static casadi_real w[{w}];
static casadi_int iw[{iw} + 1];
void adaptleg_regressor(const casadi_real *q, const casadi_real *dq, const casadi_real *dqr,
                        const casadi_real *ddqr, casadi_real *y) {{
    const casadi_real *arg[4] = {{q, dq, dqr, ddqr}};
    casadi_real *res[1] = {{y}};
    adaptleg_slotine_li(arg, res, iw, w, 0);
}}
void adaptleg_struts(const casadi_real *q, casadi_real *lengths, casadi_real *arms) {{
    const casadi_real *arg[1] = {{q}};
    casadi_real *res[2] = {{lengths, arms}};
    adaptleg_struts_(arg, res, iw, w, 0);
}}
void adaptleg_mass_and_bias(const casadi_real *q, const casadi_real *dq,
                            const casadi_real *pi, casadi_real *mass, casadi_real *bias) {{
    const casadi_real *arg[3] = {{q, dq, pi}};
    casadi_real *res[2] = {{mass, bias}};
    adaptleg_dynamics(arg, res, iw, w, 0);
}}
"""


REALS = {"double": {}, "float": {"casadi_real": "float", "casadi_int": "int"}}
# In float, CasADi still writes double literals and sin/cos/sqrt: each would promote a board's
# arithmetic to software double. Literals get an f, the functions their float forms.
FLOAT_MATH = """
/* adaptleg: single precision throughout (a Cortex-M4F's FPU has no double). */
#define sin(x) sinf(x)
#define cos(x) cosf(x)
#define sqrt(x) sqrtf(x)
"""
_DOUBLE_LITERAL = re.compile(r"(?<![\w.])(\d+\.\d*(?:[eE][-+]?\d+)?|\d+[eE][-+]?\d+)(?![\w.])")


def _single_precision(source: str) -> str:
    """CasADi's float code with float literals and float math functions."""
    head, include, body = source.partition("#include <math.h>\n")
    return head + include + FLOAT_MATH + _DOUBLE_LITERAL.sub(r"\1f", body)


def write_leg_sources(leg, struts, directory: Path, real: str = "double") -> list[Path]:
    """The C of the leg's kernels (``adaptleg_leg.c``, its header, ``wrapper.c``) into
    ``directory``, in ``real`` (double, or float for a Cortex-M4F's single-precision FPU)."""
    ca = casadi()
    functions = (slotine_li_function(leg), dynamics_function(leg), strut_function(leg, struts))
    generator = ca.CodeGenerator("adaptleg_leg.c", {"with_header": True, **REALS[real]})
    for function in functions:
        generator.add(function)
    generator.generate(str(directory) + "/")
    if real == "float":
        source = directory / "adaptleg_leg.c"
        source.write_text(_single_precision(source.read_text()))
    iw = max(f.sz_iw() for f in functions)
    w = max(f.sz_w() for f in functions)
    (directory / "wrapper.c").write_text(WRAPPER.format(w=w, iw=iw))
    return [directory / name for name in ("adaptleg_leg.c", "adaptleg_leg.h", "wrapper.c")]


def generated_leg_library(leg, struts=()) -> Path:
    """The compiled kernels of ``leg`` and its ``struts`` (generated and built once per model,
    then cached)."""
    casadi()  # (a one-line error without it, before anything is written)
    directory = cache_directory() / model_key(leg, struts)
    library = directory / "libleg.so"
    if library.exists():
        return library
    compiler = shutil.which(os.environ.get("CC", "cc"))
    if compiler is None:
        raise AdaptLegError("compiling a leg's generated kernels needs a C compiler "
                            "(Debian: build-essential)")  # fmt: skip
    partial = directory.with_name(directory.name + f".partial-{os.getpid()}")
    partial.mkdir(parents=True, exist_ok=True)
    write_leg_sources(leg, struts, partial)
    result = subprocess.run([compiler, "-O2", "-shared", "-fPIC", "-o", "libleg.so",
                             "adaptleg_leg.c", "wrapper.c", "-lm"], cwd=partial,
                            capture_output=True, text=True)  # fmt: skip
    if result.returncode != 0:
        shutil.rmtree(partial, ignore_errors=True)
        last = (result.stderr.strip().splitlines() or ["(no output)"])[-1]
        raise AdaptLegError(f"the leg's generated kernels did not compile: {last}")
    try:
        partial.rename(directory)  # atomic: a concurrent build's result is as good
    except OSError:
        shutil.rmtree(partial, ignore_errors=True)
    return library


class GeneratedLeg:
    """The generated kernels of a leg and its struts (``NativeFunction``s, column-major arrays:
    CasADi's layout): ``regressor`` writes Y(q, q̇, q̇_r, q̈_r) (n × 10·bodies),
    ``mass_and_bias`` M(q; π) (n × n) and h(q, q̇; π) (n), ``struts`` L(q) (m) and ∂L/∂q
    (m × n); ``slotine_li``, ``dynamics`` and ``strut_lengths_and_arms`` call them from Python."""

    def __init__(self, leg, struts=()) -> None:
        self.n, self.columns = leg.n, 10 * leg.body_count
        self.strut_count = len(struts)
        self.library_path = generated_leg_library(leg, tuple(struts))
        self._library = ctypes.CDLL(str(self.library_path))
        kernels = []
        for name, arity in (("adaptleg_regressor", 5), ("adaptleg_mass_and_bias", 5),
                            ("adaptleg_struts", 3)):  # fmt: skip
            function = getattr(self._library, name)
            function.argtypes = [ctypes.c_void_p] * arity
            function.restype = None
            kernels.append(NativeFunction(function, arity))
        self.regressor, self.mass_and_bias, self.struts = kernels

    def strut_lengths_and_arms(self, q) -> tuple[np.ndarray, np.ndarray]:
        """(L [m], ∂L/∂q [m/rad], shape (m, n)) at q (new arrays)."""
        q = np.ascontiguousarray(q, dtype=float)
        lengths, arms = np.zeros(self.strut_count), np.zeros((self.n, self.strut_count))
        self.struts(q.ctypes.data, lengths.ctypes.data, arms.ctypes.data)
        return lengths, arms.T.copy()

    def slotine_li(self, q, dq, dqr, ddqr) -> np.ndarray:
        """Y, shape (n, 10·bodies) (a new array)."""
        inputs = [np.ascontiguousarray(v, dtype=float) for v in (q, dq, dqr, ddqr)]
        out = np.zeros(self.n * self.columns)
        self.regressor(*(v.ctypes.data for v in inputs), out.ctypes.data)
        return out.reshape(self.columns, self.n).T.copy()

    def dynamics(self, q, dq, pi) -> tuple[np.ndarray, np.ndarray]:
        """(M, h) at (q, q̇) for inertial parameters π (new arrays)."""
        inputs = [np.ascontiguousarray(v, dtype=float) for v in (q, dq, pi)]
        mass, bias = np.zeros((self.n, self.n)), np.zeros(self.n)
        self.mass_and_bias(*(v.ctypes.data for v in inputs), mass.ctypes.data, bias.ctypes.data)
        return mass.T.copy(), bias
