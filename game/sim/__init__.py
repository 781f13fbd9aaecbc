"""The deterministic fight simulation: state, the 60 Hz step, and everything it runs.

Nothing here draws, reads the clock or uses unseeded randomness; see `step.py` for the
order the systems run in and `state.py` for what rolls back.
"""
