"""Parameter studies: every combination of the varied values, run on local
threads or on a Dask cluster, reported in the table of ``tsph sweep``."""

from __future__ import annotations

import itertools
import os
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Iterable, Mapping, Optional

from . import _core


def sweep(
    scenario: _core.Scenario,
    vary: Mapping[str, Iterable[Any]],
    *,
    client: Any = None,
    threads: Optional[int] = None,
    allow_unstable: bool = False,
) -> dict[str, list[Any]]:
    """Runs ``scenario`` at every combination of the values of ``vary``
    (dotted keys, as ``tsph sweep --vary``; the last key varies fastest) and
    returns the table that ``tsph sweep`` writes as ``sweep.csv``: a dict of
    columns, one entry per run, ready for ``pandas.DataFrame``.

    The columns are the varied keys, ``status`` (``completed``, ``diverged:
    ...``, or ``refused: ...`` for a value the physics refuses, such as C > 1),
    ``dx``, ``dt``, ``courant``, ``steps``, ``wall_seconds``, the errors
    against the exact solution at each snapshot time of ``scenario``
    (``l2_velocity_error@t``, ``energy_error@t``), ``peak_damage``,
    ``first_failure_t`` and its position, and ``energy_imbalance``; None where
    a run has no such number.

    Every combination is checked before any run: a misspelt key or a value
    of the wrong type raises ``ScenarioError``. The runs go on ``threads``
    local threads (default: one per core), or, given a
    ``dask.distributed.Client`` as ``client``, one task per run on its
    cluster; the scenarios travel to the workers as dicts.
    """
    keys = list(vary)
    combos = list(itertools.product(*(list(vary[k]) for k in keys)))
    scenarios = [scenario.with_values(dict(zip(keys, c))) for c in combos]
    snapshots = scenario.snapshots
    if client is None:
        with ThreadPoolExecutor(max_workers=threads or os.cpu_count() or 1) as pool:
            rows = list(
                pool.map(
                    lambda s: _core.sweep_row(s, snapshots, allow_unstable=allow_unstable),
                    scenarios,
                )
            )
    else:
        futures = client.map(
            _run_task,
            [s.to_dict() for s in scenarios],
            snapshots=snapshots,
            allow_unstable=allow_unstable,
            pure=False,
        )
        rows = client.gather(futures)
    header = keys + ["status"] + _core.sweep_columns(snapshots, scenario.dimension)
    table: dict[str, list[Any]] = {name: [] for name in header}
    for combo, (status, numbers) in zip(combos, rows):
        for name, value in zip(header, [*combo, status, *numbers]):
            table[name].append(value)
    return table


def _run_task(
    scenario: dict[str, Any], snapshots: list[float], allow_unstable: bool
) -> tuple[str, list[Any]]:
    """One run of a sweep on a Dask worker: the scenario as a dict, its row."""
    return _core.sweep_row(
        _core.Scenario.from_dict(scenario), snapshots, allow_unstable=allow_unstable
    )
