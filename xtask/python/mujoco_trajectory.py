"""Run an MJCF file exported by `landfish export-mjcf` in the official MuJoCo
Python package, from its keyframe `initial`, and write the trajectory as
the CSV `landfish compare --trajectory` reads.

The servos hold the keyframe's ctrl (the initial hinge angle and rate), so
this suits scenarios with a locked head; a driven hinge needs its command
every step. Nothing of landfish is used here: the file alone defines the
model, its time step and its initial state.

    python mujoco_trajectory.py landfish.xml --duration 20 --sample 0.01 --out run.csv
"""

import argparse
import csv
import sys

import mujoco


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mjcf", help="the exported MJCF file")
    parser.add_argument("--duration", type=float, required=True, help="simulated time (s)")
    parser.add_argument("--sample", type=float, required=True, help="output interval (s)")
    parser.add_argument("--out", required=True, help="the CSV file to write")
    args = parser.parse_args()

    model = mujoco.MjModel.from_xml_path(args.mjcf)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("initial").id)
    dt = model.opt.timestep
    steps = round(args.duration / dt)
    per_sample = round(args.sample / dt)
    if steps <= 0 or per_sample <= 0 or abs(per_sample * dt - args.sample) > 1e-9 * args.sample:
        print(f"--sample {args.sample} is not a whole number of the file's steps ({dt} s)", file=sys.stderr)
        return 2
    names = ["x", "y", "theta", "phi"]
    qpos = [model.joint(n).qposadr[0] for n in names]
    dof = [model.joint(n).dofadr[0] for n in names]

    with open(args.out, "w", newline="") as f:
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
            mujoco.mj_step(model, data)
            if step % per_sample == 0 or step == steps:
                row(step)
    return 0


if __name__ == "__main__":
    sys.exit(main())
