"""Taylor-SPH for stress waves, yielding, softening and damage in solids.

Scenarios have the keys of ``tsph`` scenario files; runs go at the speed of
the Rust core, release the GIL and stop at a whole step on Ctrl-C; fields,
probes and snapshots come as dicts of NumPy arrays with the columns of the
files that ``tsph run`` writes::

    import taylor_sph as ts
    sim = ts.Simulation(ts.Scenario.from_toml("scenarios/dyka_bar.toml"))
    sim.run()
    fields = sim.fields()          # {"t": ..., "x": ..., "sigma": ..., ...}

``sweep`` runs a parameter study on local threads or on a Dask cluster.
"""

from ._core import Scenario, Simulation, __version__
from ._errors import CheckpointError, RunError, ScenarioError
from ._sweep import sweep

__all__ = [
    "CheckpointError",
    "RunError",
    "Scenario",
    "ScenarioError",
    "Simulation",
    "__version__",
    "sweep",
]
