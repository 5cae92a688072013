"""landfish: the paper's two-link vehicle with a no-slip wheel, modelled by its
reduced equations (the reference), in rapier and in MuJoCo, and measured
against the reference.

    import landfish
    sc = landfish.load("sine")          # a built-in, or a TOML file
    sc.params.b = 1.2                   # edit any key of the scenario file
    run = landfish.run(sc, engine="mujoco")
    run.t, run.j_lt                     # NumPy arrays, one per column
    metrics = landfish.compare(sc)      # the metrics and gates of metrics.json
    which = landfish.fit(sc, engine="rapier")  # which landfish it is (fit --json)
    xml = landfish.export_mjcf(sc)      # the MJCF MuJoCo runs

Runs, comparisons and exports release the GIL. Errors raise InputError (bad
input) or RunError (a run that could not finish), both LandfishError.
"""

# MuJoCo's own package first: it loads the libmujoco.so.3.17.0 of its wheel,
# which the extension then shares by SONAME wherever pip put the two (a
# --user install, another site-packages) and its runpath would not reach.
import mujoco as _mujoco  # noqa: F401

from ._errors import InputError, LandfishError, RunError
from ._landfish import (
    Run,
    Scenario,
    Section,
    __version__,
    compare,
    ctrl_trace,
    engines,
    export_mjcf,
    fit,
    load,
    run,
    scenarios,
)

__all__ = [
    "InputError",
    "LandfishError",
    "Run",
    "RunError",
    "Scenario",
    "Section",
    "__version__",
    "compare",
    "ctrl_trace",
    "engines",
    "export_mjcf",
    "fit",
    "load",
    "run",
    "scenarios",
]
