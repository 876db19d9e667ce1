"""Type stubs of the extension module ``taylor_sph._core``."""

from os import PathLike
from typing import Any, Callable, Optional, Union

import numpy as np
import numpy.typing as npt

__version__: str

Columns = dict[str, npt.NDArray[np.float64]]

class Scenario:
    """A bar (1D) or a body in plane strain (2D), with the keys of a ``tsph``
    scenario file."""

    @staticmethod
    def from_toml(path: Union[str, PathLike[str]]) -> Scenario:
        """Reads a scenario file; errors name its line and dotted key."""
    @staticmethod
    def from_toml_str(text: str, name: str = "<string>") -> Scenario:
        """Parses a scenario from TOML text; ``name`` stands for the file in messages."""
    @staticmethod
    def from_dict(d: dict[str, Any]) -> Scenario:
        """A scenario from nested dicts with the keys of the file."""
    def with_values(self, values: dict[str, Any]) -> Scenario:
        """The same scenario with values at dotted keys, as ``tsph --set``."""
    def to_dict(self) -> dict[str, Any]:
        """The scenario as nested dicts, the keys of the file."""
    def to_toml(self) -> str:
        """The scenario as TOML text: what ``tsph run`` writes as ``scenario.toml``."""
    @property
    def dimension(self) -> int:
        """1 for a bar, 2 for a body in plane strain, 3 for a solid."""
    @property
    def path(self) -> str:
        """The file it was read from, or ``<dict>``, ``<string>``."""
    @property
    def name(self) -> Optional[str]:
        """Its ``name``, if it has one."""
    @property
    def snapshots(self) -> list[float]:
        """Its snapshot times (s)."""

class Simulation:
    """A scenario built into particles, operators and a state, ready to run."""

    def __init__(
        self, scenario: Scenario, *, allow_unstable: bool = False, spin: bool = False
    ) -> None:
        """Builds the scenario with the checks of ``tsph run`` (C <= 1 unless
        ``allow_unstable``); raises ``ScenarioError``."""
    def run(
        self, *, progress: bool | Callable[[int, int], object] | None = None
    ) -> None:
        """Runs to the end time, the GIL released. ``progress=True`` draws a
        bar on stderr; a callable is called as ``progress(step, total_steps)``
        after every step, from the stepping thread. KeyboardInterrupt, or an
        exception of the callable, stops it after a whole step; a diverged
        run raises ``RunError``."""
    def advance(
        self, steps: int, *, progress: bool | Callable[[int, int], object] | None = None
    ) -> None:
        """Advances ``steps`` steps (fewer at the end time), as ``run``."""
    @property
    def t(self) -> float:
        """The time of the current state (s)."""
    @property
    def steps(self) -> int:
        """The steps taken."""
    @property
    def total_steps(self) -> int:
        """The steps of the whole run."""
    @property
    def done(self) -> bool:
        """Whether the run has reached its end time."""
    @property
    def dt(self) -> float:
        """The time step (s)."""
    @property
    def particles(self) -> int:
        """The real particles."""
    @property
    def scenario(self) -> Scenario:
        """The scenario it was built from."""
    def fields(self) -> Columns:
        """The real particles now, with the columns of ``snapshots.csv``; each
        array a copy of its own, which later steps do not change."""
    def probes(self) -> Columns:
        """The probe histories, with the columns of ``probes.csv``."""
    def snapshots(self) -> Columns:
        """The snapshots so far, with the columns of ``snapshots.csv``."""
    def exact_fields(self) -> Columns:
        """The exact solution now (``t``, position, velocity, stress); ValueError where none."""
    def edges(self) -> Columns:
        """The loads of the ``[[boundary]]`` entries, the columns of ``edges.csv``."""
    def summary(self) -> dict[str, Any]:
        """What ``summary.json`` says of the run so far."""
    def save(self, path: Union[str, PathLike[str]]) -> None:
        """Writes a checkpoint of the run so far, whole or not at all."""
    @staticmethod
    def load(path: Union[str, PathLike[str]]) -> Simulation:
        """The simulation of a checkpoint of ``save()`` or ``tsph run --checkpoint-every``."""

def sweep_columns(snapshots: list[float], dimension: int) -> list[str]:
    """The numeric columns of a sweep's table."""

def sweep_row(
    scenario: Scenario, snapshots: list[float], *, allow_unstable: bool = False
) -> tuple[str, list[Optional[float]]]:
    """Runs one scenario of a sweep; its status and numbers."""
