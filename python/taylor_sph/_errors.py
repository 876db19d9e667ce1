"""The exceptions of taylor_sph, raised by its Rust core."""

from __future__ import annotations

from typing import Any, Optional


class ScenarioError(ValueError):
    """A scenario that cannot be read or run: the message of ``tsph`` (file,
    line, dotted key, what is accepted), and the dotted ``key`` at fault where
    there is one (``"kernel.h_over_dx"``), else None."""

    def __init__(self, message: str, key: Optional[str] = None) -> None:
        super().__init__(message)
        self.key = key


class RunError(RuntimeError):
    """A run that failed (the scheme diverged). ``state`` holds the fields of
    the last good state (as ``Simulation.fields()``), reached after ``step``
    steps at time ``t``; the simulation keeps that state too."""

    def __init__(self, message: str, state: dict[str, Any], step: int, t: float) -> None:
        super().__init__(message)
        self.state = state
        self.step = step
        self.t = t


class CheckpointError(ValueError):
    """A file that is not a checkpoint, is damaged, or is of a run that this
    scenario cannot continue."""
