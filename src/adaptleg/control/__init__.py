"""Discrete-time controllers: immutable gains, explicit state, a pure compiled ``step``.

What a user holds is the object of each (``controllers``: ``SagittalAdaptiveController`` …),
which owns gains, state and buffers and returns values the caller owns; below are the pure steps
the compiled loops run.

Conventions shared by every controller and estimator here:

* ``make_*_params(...)`` validates gains on the Python side and returns an immutable NamedTuple;
  ``*_initial_state(...)`` returns the state at t = 0.
* Every law and estimator has one step signature, ``*_step(params, state, <measurements>,
  dt_s, spare) -> (output, new_state)``, numba-compiled and pure: it never modifies ``state``.
  A state that holds arrays is double-buffered: the step writes the new arrays into ``spare``'s
  and returns them in ``new_state``, so a 1 kHz loop runs without allocation: from Python keep
  two states (``adaptleg.compiled.spare_state``) and swap them after each step; every compiled
  loop keeps both in one ``buffer_pair`` and stores each new state with ``store_into``
  (``adaptleg.compiled.buffers``). A state of scalars is returned new and ``spare`` is not
  written (pass the state itself).
* Integrators include the current sample; adaptive laws are forward Euler (the output uses θ_k,
  then θ_{k+1} = θ_k + dt·θ̇_k); linear reference models are advanced exactly (zero-order hold).
* Non-finite input (a NaN or infinite measurement or reference): the step holds its last output,
  leaves every adaptive parameter, integrator and filter untouched, and counts the fault in
  ``state.fault_count`` (consecutive faulty steps; 0 after a good one). Nothing non-finite ever
  reaches θ or the output; the caller (simulator, hardware host) decides when a fault run is fatal.
"""
