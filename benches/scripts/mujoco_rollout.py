#!/usr/bin/env python3
"""Times MuJoCo's own C loop on the exported `sine` model, to compare with
the mujoco-rs raw loop of `cargo bench --bench engines` (`mujoco/raw`).

Not part of the build or of CI; needs the official Python binding at the
MuJoCo version mujoco-rs links (3.17.0):

    python3 -m venv /tmp/mjvenv && /tmp/mjvenv/bin/pip install mujoco==3.17.0 numpy
    cargo run --release --bin landfish -- export-mjcf --scenario sine --out /tmp/sine.xml
    /tmp/mjvenv/bin/python benches/scripts/mujoco_rollout.py /tmp/sine.xml

`mujoco.rollout` steps a model from a given state with an open-loop ctrl
sequence, in C (rollout.cc: mj_setState, then per step the ctrl copy and
mj_step). The `sine` controller is open loop (its α̇ depends on time only),
so the ctrl sequence the harness would send, (φ_c, α_c) integrated from the
keyframe's ctrl with α̇ evaluated at mid-step exactly as mujoco_model and
benches::RawMujoco do, is computed up front here and gives the same run.
The script prints the final state of the rollout (to compare with the Rust
loop's, e.g. `cargo bench -p benches --bench profile -- mujoco/raw 1`) and
the best and median thread CPU time and wall time per call and per step, for the bench's 1000
steps (one simulated second) and for 20000 steps (to show the per-call
overhead of the Python wrapper), and for a plain Python loop of mj_step.
"""

import math
import statistics
import sys
import time

import mujoco
import numpy as np
from mujoco import rollout

# The `sine` scenario's control law: α̇ = −amplitude·sin(omega·t + phase).
AMPLITUDE, OMEGA, PHASE = 1.0, 1.0, 0.0


def ctrl_sequence(model, ctrl0, steps):
    """(φ_c, α_c) for each step, as the harness integrates them."""
    dt = model.opt.timestep
    half = 0.5 * dt
    phi, alpha = float(ctrl0[0]), float(ctrl0[1])
    out = np.empty((steps, 2))
    for n in range(steps):
        t = n * dt
        alpha_dot = -AMPLITUDE * math.sin(OMEGA * (t + half) + PHASE)
        out[n] = (phi, alpha)
        phi += dt * (alpha + half * alpha_dot)
        alpha += dt * alpha_dot
    return out


def initial(model, data):
    key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, "initial")
    mujoco.mj_resetDataKeyframe(model, data, key)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state, spec)
    return state, data.ctrl.copy()


def timed(f, repeats, clock):
    times = []
    for _ in range(repeats):
        start = clock()
        f()
        times.append(clock() - start)
    return min(times), statistics.median(times)


# The thread's CPU time, as the Rust benches measure (one MjData: rollout
# steps in the calling thread), and wall time.
CLOCKS = [("thread CPU", time.thread_time), ("wall", time.perf_counter)]


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "/tmp/sine.xml"
    model = mujoco.MjModel.from_xml_path(path)
    data = mujoco.MjData(model)
    state0, ctrl0 = initial(model, data)
    print(f"MuJoCo {mujoco.__version__}, {path}, dt = {model.opt.timestep}")
    for steps, repeats in [(1000, 200), (20000, 20)]:
        ctrl = ctrl_sequence(model, ctrl0, steps)
        states = np.empty((1, steps, state0.size))
        run = lambda: rollout.rollout(model, data, state0, ctrl, state=states)
        run()
        # FULLPHYSICS state: time, qpos (x, y, θ, φ, wheel_z, spin), qvel ...
        final = states[0, -1]
        nq = model.nq
        print(f"rollout {steps} steps: final t, x, y, theta, phi = "
              f"{final[0]!r}, {final[1]!r}, {final[2]!r}, {final[3]!r}, {final[4]!r}"
              f"; alpha = {final[1 + nq + 3]!r}")
        for name, clock in CLOCKS:
            best, median = timed(run, repeats, clock)
            print(f"rollout {steps} steps, {name}: best {best * 1e3:.3f} ms, median {median * 1e3:.3f} ms"
                  f" per call; median {median / steps * 1e6:.3f} us/step")

    steps = 1000
    ctrl = ctrl_sequence(model, ctrl0, steps)

    def python_loop():
        mujoco.mj_setState(model, data, state0, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        for n in range(steps):
            data.ctrl[:] = ctrl[n]
            mujoco.mj_step(model, data)

    for name, clock in CLOCKS:
        best, median = timed(python_loop, 100, clock)
        print(f"python loop {steps} steps, {name}: best {best * 1e3:.3f} ms, median {median * 1e3:.3f} ms"
              f" per call; median {median / steps * 1e6:.3f} us/step")


if __name__ == "__main__":
    main()
