"""Errors the package raises: bad input before any work, or a run that cannot go on."""


class ConfigError(ValueError):
    """A parameter is missing or outside its allowed range; raised before any work starts."""


class SimulationError(RuntimeError):
    """A run stopped because its result would be garbage; nothing is written."""


class CollapseError(SimulationError):
    """Inelastic collapse: collisions pile up in finite time (rigid engine)."""


class InstabilityError(SimulationError):
    """The time step is too large for the state (soft engine): overlap, NaN, pass-through."""


class RunFileError(OSError):
    """A run file is missing, damaged, changed after the run, or not the run its path and
    the config say it is; the message names the file."""
