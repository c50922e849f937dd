"""Closed-loop simulation: fixed-step plant integration, controllers at their own periods, runs.

The compiled loops count their due steps up (``k == next_control``, then ``next_control +=
controller_steps``) instead of testing ``k % controller_steps == 0``: that is an integer division
by a run-time divisor at every plant step, 0.02 s of sagittal-tracking's 200 000 steps.
"""
