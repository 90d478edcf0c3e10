"""granularFoam's Python tools (silo mesh, case set-up, runs, fits, figures)."""

__version__ = "0.1.0"
