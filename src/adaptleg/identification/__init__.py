"""Identifying a leg from its logs: exciting trajectories (``excitation``)."""
