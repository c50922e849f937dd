"""The real leg's side of adaptleg: the host that runs the boards over their links (``host``),
the firmware emulator that stands in for the leg and its boards (``emulated_leg``,
``emulator``), and the hardware log as a run (``hardware_log``)."""
