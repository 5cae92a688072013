"""Replay an MJCF file exported by `landfish export-mjcf --target mjx` in MJX
(JAX on the CPU, 64-bit) from its keyframe `initial`, writing before each
MJX step the ctrl that `--ctrl-trace` recorded, and write the trajectory as
the CSV `landfish compare --trajectory` reads.

The command is computed once, by landfish; this replays it. In open loop
(a locked head, a sine gait) it is the command itself; in closed loop it is
the command MuJoCo's own states gave.

    python mjx_trajectory.py landfish.xml --trace ctrl.csv --sample 0.01 --out run.csv
"""

import argparse
import csv
import sys

import jax

jax.config.update("jax_enable_x64", True)

import jax.numpy as jnp  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from mujoco import mjx  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mjcf", help="the exported MJCF file")
    parser.add_argument("--trace", required=True, help="the ctrl trace, one row per MuJoCo step")
    parser.add_argument("--sample", type=float, required=True, help="output interval (s)")
    parser.add_argument("--out", required=True, help="the CSV file to write")
    args = parser.parse_args()

    model = mujoco.MjModel.from_xml_path(args.mjcf)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("initial").id)
    trace = np.loadtxt(args.trace, delimiter=",", skiprows=1, ndmin=2)
    h = model.opt.timestep
    per_sample = round(args.sample / h)
    if per_sample <= 0 or abs(per_sample * h - args.sample) > 1e-9 * args.sample:
        print(f"--sample {args.sample} is not a whole number of the file's steps ({h} s)", file=sys.stderr)
        return 2
    names = ["x", "y", "theta", "phi"]
    qpos = jnp.array([model.joint(n).qposadr[0] for n in names])
    dof = jnp.array([model.joint(n).dofadr[0] for n in names])

    mx = mjx.put_model(model)
    dx = mjx.put_data(model, data)

    def step(dx, ctrl):
        dx = mjx.step(mx, dx.replace(ctrl=ctrl))
        return dx, (dx.qpos[qpos], dx.qvel[dof])

    trace_j = jnp.asarray(trace)
    # The first step outside the scan: with 64-bit mode on, put_data's
    # contact indices are int32 and a step's are int64, and a scan's carry
    # must keep its types.
    dx, (q_first, v_first) = jax.jit(step)(dx, trace_j[0])
    _, (q, v) = jax.jit(lambda dx, rest: jax.lax.scan(step, dx, rest))(dx, trace_j[1:])
    q = np.concatenate([np.asarray(q_first)[None], np.asarray(q)])
    v = np.concatenate([np.asarray(v_first)[None], np.asarray(v)])
    q0 = np.asarray(data.qpos)[np.asarray(qpos)]
    v0 = np.asarray(data.qvel)[np.asarray(dof)]

    steps = len(trace)
    with open(args.out, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["t", "x", "y", "theta", "phi", "alpha", "x_dot", "y_dot", "theta_dot"])

        def row(t, qs, vs):
            out.writerow([repr(t)] + [repr(float(x)) for x in list(qs) + [vs[3]] + list(vs[:3])])

        row(0.0, q0, v0)
        for k in range(per_sample, steps + 1, per_sample):
            row(k * h, q[k - 1], v[k - 1])
        if steps % per_sample:
            row(steps * h, q[steps - 1], v[steps - 1])
    return 0


if __name__ == "__main__":
    sys.exit(main())
