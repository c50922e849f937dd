"""Identifying a leg from its logs: exciting trajectories (``excitation``), the log's angles and
torques (``joint_log``), the least-squares fit (``least_squares``), the physical check
(``physical_consistency``) and the whole identification (``log_identification``); the knee
law's θ of chapter 5's rigs from theirs (``knee_identification``), and the knee's exciting
trajectory (``knee_excitation``)."""
