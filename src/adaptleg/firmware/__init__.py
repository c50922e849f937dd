"""The boards' C controllers from Python: the host build of ``firmware/`` loaded with ctypes.

The firmware (C99, float32) exists beside the Python steps; ``host_library`` builds its host
shared library with the system's ``cc`` and the project's warning flags, and ``bindings`` holds
the ctypes mirrors of its structs and the conversions from the Python gains and states, so a test
can run both on the same inputs and fail on any divergence.
"""
