"""The one fixed-step integrator of every plant: classical RK4 on a plant's ``derivative``.

Each plant is a NamedTuple of its parameters with a class attribute ``STATE_SIZE``
(``FixedShinKnee``, ``SagittalLegPlant``, ``ForceRig``, ``HybridPlant``), and registers its
ẋ = f(x, u, t), a compiled kernel, with ``register_plant``: x comes in as a tuple of
``STATE_SIZE`` floats and ẋ goes out as one; the actuation u is a tuple of floats too.
``rk4_step`` integrates any of them:

    k1 = f(x, u, t)                 k2 = f(x + h·k1, u, t + h)        h = dt/2
    k3 = f(x + h·k2, u, t + h)      k4 = f(x + dt·k3, u, t + dt)
    x ← x + dt/6·(k1 + 2·k2 + 2·k3 + k4)             u held over the step (zero-order hold)

Numba compiles one step per plant class (static dispatch by type: no function pointer, so the
loops that call it stay cacheable, which a derivative passed as an argument would not be). The
step's source is written out for the class's state size, every stage a tuple of scalars, so the
stages live in registers rather than in scratch arrays. The derivative should be compiled
``inline="always"``: called as a function, the plant's parameters (dozens of floats) are passed
by value four times a step. (What each cost: benchmarks/README.md.)
"""

from __future__ import annotations

from adaptleg.compiled import compiled_overload, kernel
from adaptleg.errors import InvalidInputError

# Plant class -> its RK4 step ``(plant, x, u, t, dt)`` as Python source compiled once (``exec``),
# around the plant's derivative kernel: what ``rk4_step`` and the plant's inline step compile.
_STEPS: dict[type, object] = {}


def register_plant(plant_class: type, derivative):
    """Make ``rk4_step`` integrate ``plant_class`` (a NamedTuple with ``STATE_SIZE``) with
    ``derivative``, a compiled kernel ``(plant, x, u, t) -> ẋ`` on tuples of floats.

    Returns the plant's own step ``(plant, x, u, t, dt)``: the same generated source as
    ``rk4_step``'s, compiled ``inline="always"``, for a loop that integrates this one plant. Inlined
    into the loop, the loop's registers are not spilled around a call at every plant step
    (sagittal-tracking 0.96× of its time, the squat 0.90×, signals bit-identical); numba's
    inlining of the ``rk4_step`` overload itself miscompiled the same loop (see below).
    """
    if not isinstance(getattr(plant_class, "STATE_SIZE", None), int):
        raise TypeError(f"{plant_class.__name__} needs an integer STATE_SIZE")
    namespace = {"derivative": derivative}
    exec(_step_source(plant_class.STATE_SIZE), namespace)  # noqa: S102  (from a state size)
    _STEPS[plant_class] = namespace["step"]
    # Not cached on its own: it has no source file, and it only ever runs inlined into a loop.
    return kernel(inline="always", cache=False)(namespace["step"])


def registered_plant(plant) -> type:
    """The class of ``plant``, or a one-line error when it has no registered derivative."""
    if type(plant) not in _STEPS:
        known = ", ".join(c.__name__ for c in _STEPS)
        raise InvalidInputError(
            f"{type(plant).__name__} is not a registered plant (registered: {known})"
        )
    return type(plant)


def rk4_step(plant, x, u, t, dt):
    """One RK4 step of ``plant`` in place on the state array ``x`` (compiled only)."""
    raise NotImplementedError("called from compiled code only")


def _step_source(n: int) -> str:
    """The source of ``rk4_step`` for a state of ``n`` entries."""

    def stage(base: str, step: str) -> str:
        return "(" + ", ".join(f"x[{i}] + {step} * {base}[{i}]" for i in range(n)) + ",)"

    state = "(" + ", ".join(f"x[{i}]" for i in range(n)) + ",)"
    lines = [
        "def step(plant, x, u, t, dt):",
        "    h = 0.5 * dt",
        f"    a = derivative(plant, {state}, u, t)",
        f"    b = derivative(plant, {stage('a', 'h')}, u, t + h)",
        f"    c = derivative(plant, {stage('b', 'h')}, u, t + h)",
        f"    d = derivative(plant, {stage('c', 'dt')}, u, t + dt)",
        *(f"    x[{i}] += dt / 6.0 * (a[{i}] + 2.0 * b[{i}] + 2.0 * c[{i}] + d[{i}])"
          for i in range(n)),
    ]  # fmt: skip
    return "\n".join(lines) + "\n"


# Not ``inline="always"``: numba's IR inlining of this overload into the loops miscompiled
# sagittal-tracking (wrong results, found by the loops' bit-identity check); see also
# control/sagittal_law.py.
@compiled_overload(rk4_step)
def _rk4_step(plant, x, u, t, dt):
    plant_class = getattr(plant, "instance_class", None)
    return _STEPS.get(plant_class) if isinstance(plant_class, type) else None


@kernel
def rk4_advance(plant, x, u, first_step, dt, steps):
    """RK4 steps ``first_step`` … ``first_step + steps − 1`` with u held; step k starts at
    t = k·dt, the time the compiled loops use, so both integrate the same (to the bit)."""
    for k in range(first_step, first_step + steps):
        rk4_step(plant, x, u, k * dt, dt)
