"""MuJoCo's own identification of a landfish whose head mass was edited in
its MJCF file: `cargo xtask test-sysid`'s Python side.

The exported MJCF of `sine` (`landfish export-mjcf --ctrl-trace`) gets its
head body's mass multiplied by --factor in the XML; the official `mujoco`
package replays the edited file under the exported ctrl trace
(mujoco_trajectory.py's replay, written as the CSV `landfish fit
--trajectory` reads); then `mujoco.sysid` identifies the head mass of the
*unedited* file from that CSV's state signals (the qpos and qvel of x, y,
theta and phi), with the interval `mujoco.sysid.calculate_intervals` gives.
The result goes to --result as JSON for the Rust side, which runs `landfish
fit` on the same CSV and judges both.

    python mujoco_sysid.py --landfish target/release/landfish --dir target/sysid-check --factor 1.05 --result sysid.json
"""

import argparse
import json
import math
import os
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import mujoco
import numpy as np
from absl import logging as absl_logging

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mujoco_trajectory  # noqa: E402

SCENARIO = "sine"
SAMPLE = 0.01
HEAD = "head"
# The CSV's state columns and the MuJoCo state signals they are.
SIGNALS = [
    ("x", "x_qpos"),
    ("y", "y_qpos"),
    ("theta", "theta_qpos"),
    ("phi", "phi_qpos"),
    ("x_dot", "x_qvel"),
    ("y_dot", "y_qvel"),
    ("theta_dot", "theta_qvel"),
    ("alpha", "phi_qvel"),
]


class Failure(Exception):
    """A failed step, said in one line."""


def edit_head_mass(source: str, target: str, factor: float) -> tuple[float, float]:
    """Write `source` to `target` with the head body's inertial mass times
    `factor`; the mass before and after."""
    # Comments kept: the exported file's header says what its dynamics
    # rely on, and the edited file should still say it.
    tree = ET.parse(source, parser=ET.XMLParser(target=ET.TreeBuilder(insert_comments=True)))
    heads = tree.getroot().findall(f".//body[@name='{HEAD}']")
    if len(heads) != 1:
        raise Failure(f"{source}: {len(heads)} bodies named `{HEAD}`, expected one")
    inertial = heads[0].find("inertial")
    if inertial is None or inertial.get("mass") is None:
        raise Failure(f"{source}: the `{HEAD}` body has no <inertial mass=…> to edit")
    mass = float(inertial.get("mass"))
    edited = mass * factor
    inertial.set("mass", repr(edited))
    tree.write(target, encoding="unicode")
    # The edit must be what MuJoCo compiles, and nothing else.
    a, b = mujoco.MjModel.from_xml_path(source), mujoco.MjModel.from_xml_path(target)
    if b.body(HEAD).mass[0] != edited or not np.array_equal(np.delete(a.body_mass, b.body(HEAD).id), np.delete(b.body_mass, b.body(HEAD).id)):
        raise Failure(f"{target}: the compiled masses are not the file's with the head's × {factor}")
    return mass, edited


def sysid_head_mass(mjcf: str, trace: list[list[float]], csv_path: str) -> dict:
    """`mujoco.sysid`'s estimate of the head mass of `mjcf` from the state
    columns of `csv_path`, the run of the edited file under `trace`."""
    from mujoco import sysid

    spec = mujoco.MjSpec.from_file(mjcf)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("initial").id)
    initial_state = sysid.create_initial_state(model, data.qpos, data.qvel, data.act)
    dt = model.opt.timestep
    # One ctrl per step and one more: sysid rolls out len - 1 steps, the
    # last control never applied (its `timeseries2array`).
    ctrl = np.array(trace + [trace[-1]])
    control = sysid.TimeSeries(np.arange(len(ctrl)) * dt, ctrl)
    resampled = control.resample(target_dt=dt)
    if resampled.data.shape != ctrl.shape or np.max(np.abs(resampled.data - ctrl)) > 1e-12:
        raise Failure("sysid's resampling of the ctrl trace at the model's step is not the trace itself")

    with open(csv_path) as f:
        header = f.readline().strip().split(",")
    columns = np.genfromtxt(csv_path, delimiter=",", skip_header=1)
    at = {name: i for i, name in enumerate(header)}
    times = columns[:, at["t"]]
    measured = sysid.TimeSeries.from_names(
        times,
        columns[:, [at[c] for c, _ in SIGNALS]],
        model,
        [s for _, s in SIGNALS],
    )

    nominal = model.body(HEAD).mass[0]
    params = sysid.ParameterDict()
    params.add(
        sysid.Parameter(
            "head_mass",
            nominal=nominal,
            min_value=0.5 * nominal,
            max_value=2.0 * nominal,
            modifier=lambda s, p: setattr(s.body(HEAD), "mass", float(p.value[0])),
        )
    )
    # The file has no sensors: the measured signals are qpos and qvel,
    # which sysid takes only when told sensors may be missing (and then
    # warns that the widths differ, which is what is meant here).
    verbosity = absl_logging.get_verbosity()
    absl_logging.set_verbosity(absl_logging.ERROR)
    try:
        sequences = sysid.ModelSequences("landfish", spec, SCENARIO, initial_state, control, measured, allow_missing_sensors=True)
    finally:
        absl_logging.set_verbosity(verbosity)
    residual_fn = sysid.build_residual_fn(models_sequences=[sequences])
    start_residual = np.concatenate(residual_fn(params.as_vector(), params.copy())[0])

    start = time.perf_counter()
    opt_params, result = sysid.optimize(params, residual_fn, optimizer="mujoco", verbose=False)
    # The intervals as mujoco.sysid's own save_results and report make them.
    residuals, _, _ = residual_fn(result.x, opt_params, return_pred_all=True)
    _, intervals = sysid.calculate_intervals(residuals, result.jac)
    seconds = time.perf_counter() - start

    estimate = float(opt_params["head_mass"].value[0])
    half = float(intervals[0])
    end_residual = np.concatenate(residuals)
    return {
        "file_mass": float(nominal),
        "estimate": estimate,
        "interval_half_width": half,
        "factor": estimate / nominal,
        "factor_interval": [(estimate - half) / nominal, (estimate + half) / nominal],
        "residual_rms_start": float(np.sqrt(np.mean(start_residual**2))),
        "residual_rms": float(np.sqrt(np.mean(end_residual**2))),
        "residuals": int(end_residual.size),
        "seconds": seconds,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--landfish", required=True, help="the landfish binary")
    parser.add_argument("--dir", required=True, help="where the files go")
    parser.add_argument("--factor", type=float, required=True, help="the head mass's factor written into the XML")
    parser.add_argument("--result", required=True, help="the JSON file to write")
    args = parser.parse_args()

    import mujoco.sysid

    # A missing extra leaves mujoco.sysid importable and empty.
    if not hasattr(mujoco.sysid, "optimize"):
        print("mujoco.sysid has no `optimize`: the packages of mujoco's `sysid` extra are missing from this environment", file=sys.stderr)
        return 1
    if not (math.isfinite(args.factor) and args.factor > 0):
        print(f"--factor {args.factor} is not a positive number", file=sys.stderr)
        return 2

    os.makedirs(args.dir, exist_ok=True)
    file = lambda name: os.path.join(args.dir, name)  # noqa: E731
    try:
        exported = subprocess.run(
            [args.landfish, "export-mjcf", "--scenario", SCENARIO, "--out", file("exported.xml"), "--ctrl-trace", file("ctrl.csv")],
            capture_output=True,
            text=True,
        )
        if exported.returncode != 0:
            last = (exported.stderr.strip().splitlines() or [""])[-1]
            raise Failure(f"landfish export-mjcf failed (exit {exported.returncode}): {last}")
        mass, edited = edit_head_mass(file("exported.xml"), file("edited.xml"), args.factor)
        model = mujoco.MjModel.from_xml_path(file("edited.xml"))
        trace = mujoco_trajectory.read_trace(file("ctrl.csv"), model.nu)
        per_sample = mujoco_trajectory.steps_per_sample(model, SAMPLE)
        mujoco_trajectory.write_run(model, len(trace), per_sample, trace, file("edited.csv"))
        result = sysid_head_mass(file("exported.xml"), trace, file("edited.csv"))
    except (Failure, mujoco_trajectory.InputError) as e:
        print(e, file=sys.stderr)
        return 1
    except OSError as e:
        print(f"cannot run or write a step: {e}", file=sys.stderr)
        return 1
    result.update({"edited_mass": edited, "edit_factor": args.factor, "trajectory": file("edited.csv")})
    assert result["file_mass"] == mass
    with open(args.result, "w") as f:
        json.dump(result, f, indent=2)
    print(
        f"mujoco.sysid: head mass {result['estimate']:.6f} ± {result['interval_half_width']:.2e} kg "
        f"(file {mass}, edited {edited}): factor {result['factor']:.6f}, {result['seconds']:.1f} s"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
