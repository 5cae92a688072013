"""Run an MJCF file exported by `landfish export-mjcf` in the official MuJoCo
Python package, from its keyframe `initial`, and write the trajectory as
the CSV `landfish compare --trajectory` reads.

Without `--trace` the servos hold the keyframe's ctrl (the initial hinge
angle and rate), which suits scenarios with a locked head; nothing of
landfish is used then: the file alone defines the model, its time step and
its initial state. A driven hinge needs its command every step: with
`--trace` (the CSV `landfish export-mjcf --ctrl-trace` writes, one row per
MuJoCo step) each step's ctrl is written before it, and the run lasts as
many steps as the trace has rows.

    python mujoco_trajectory.py landfish.xml --duration 20 --sample 0.01 --out run.csv
    python mujoco_trajectory.py landfish.xml --trace ctrl.csv --sample 0.01 --out run.csv
"""

import argparse
import csv
import sys

import mujoco


class InputError(Exception):
    """A bad argument or file, said in one line."""


def read_trace(path: str, nu: int) -> list[list[float]]:
    """The ctrl trace `landfish export-mjcf --ctrl-trace` wrote, one row of
    `nu` values per MuJoCo step."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or rows[0] != ["ctrl_phi", "ctrl_alpha"]:
        raise InputError(f"{path}: not a ctrl trace (its header must be ctrl_phi,ctrl_alpha)")
    try:
        trace = [[float(x) for x in r] for r in rows[1:]]
    except ValueError as e:
        raise InputError(f"{path}: a ctrl value is not a number ({e})") from None
    if not trace:
        raise InputError(f"{path}: the trace has no rows (one per MuJoCo step)")
    widths = {len(r) for r in trace}
    if widths != {nu}:
        raise InputError(f"{path}: rows of {sorted(widths)} values; the file's model has {nu} actuators")
    return trace


def steps_per_sample(model: mujoco.MjModel, sample: float) -> int:
    """How many of the model's steps make one output interval."""
    dt = model.opt.timestep
    per_sample = round(sample / dt)
    if per_sample <= 0 or abs(per_sample * dt - sample) > 1e-9 * sample:
        raise InputError(f"--sample {sample} is not a whole number of the file's steps ({dt} s)")
    return per_sample


def write_run(model: mujoco.MjModel, steps: int, per_sample: int, trace: list[list[float]] | None, out_path: str) -> None:
    """Run `model` from its keyframe `initial` for `steps` steps (each
    step's ctrl from `trace` where given, else the keyframe's held) and
    write every `per_sample`-th state, and the last, as the CSV `landfish
    compare --trajectory` reads."""
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("initial").id)
    dt = model.opt.timestep
    names = ["x", "y", "theta", "phi"]
    qpos = [model.joint(n).qposadr[0] for n in names]
    dof = [model.joint(n).dofadr[0] for n in names]

    with open(out_path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["t", "x", "y", "theta", "phi", "alpha", "x_dot", "y_dot", "theta_dot", "tau"])

        def row(step: int) -> None:
            q = [data.qpos[i] for i in qpos]
            v = [data.qvel[i] for i in dof]
            # The servos' force on the hinge over the last step; none
            # before the first.
            tau = repr(float(data.qfrc_actuator[dof[3]])) if step > 0 else ""
            out.writerow([repr(step * dt)] + [repr(float(x)) for x in q + [v[3]] + v[:3]] + [tau])

        row(0)
        for step in range(1, steps + 1):
            if trace is not None:
                data.ctrl[:] = trace[step - 1]
            mujoco.mj_step(model, data)
            if step % per_sample == 0 or step == steps:
                row(step)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mjcf", help="the exported MJCF file")
    duration = parser.add_mutually_exclusive_group(required=True)
    duration.add_argument("--duration", type=float, help="simulated time (s), the servos holding the keyframe's ctrl")
    duration.add_argument("--trace", help="the ctrl trace, one row per MuJoCo step")
    parser.add_argument("--sample", type=float, required=True, help="output interval (s)")
    parser.add_argument("--out", required=True, help="the CSV file to write")
    args = parser.parse_args()

    model = mujoco.MjModel.from_xml_path(args.mjcf)
    try:
        trace = None if args.trace is None else read_trace(args.trace, model.nu)
        steps = len(trace) if trace is not None else round(args.duration / model.opt.timestep)
        per_sample = steps_per_sample(model, args.sample)
        if steps <= 0:
            raise InputError(f"--duration {args.duration} is shorter than one step of the file ({model.opt.timestep} s)")
    except InputError as e:
        print(e, file=sys.stderr)
        return 2
    write_run(model, steps, per_sample, trace, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
