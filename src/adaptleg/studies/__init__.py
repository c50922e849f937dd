"""Studies: what runs many scenarios — batches, sweeps, controller comparisons, benchmarks.

This layer sits above ``scenarios`` (it runs them by name) and below the CLI.
"""
