#!/usr/bin/env python3
"""Summarises the last `cargo bench -p benches` run from criterion's JSON:
per-iteration time and per-step cost of the `engines` ids, the two target
ratios (harness/raw <= 1.10, analytic/rk4 <= 0.05 x mujoco/raw), cost per simulated second against dt (`scaling`) and the
two-core speed-ups (`parallel`). Standard library only; not run by CI.

    python3 benches/scripts/ratios.py [TARGET_DIR]

TARGET_DIR defaults to $CARGO_TARGET_DIR, else ./target. Times are
criterion's point estimates of the slope (its headline number) and, in
brackets, of the median.
"""

import json
import os
import sys
from pathlib import Path

STEPS = 1000  # one simulated second of `sine` at dt = 1e-3


def load(root):
    out = {}
    for bench in root.glob("**/new/benchmark.json"):
        meta = json.loads(bench.read_text())
        est = json.loads((bench.parent / "estimates.json").read_text())
        slope = (est.get("slope") or est["mean"])["point_estimate"]
        out[meta["full_id"]] = (slope, est["median"]["point_estimate"])
    return out


def fmt(ns):
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("us", 1e3)):
        if ns >= scale:
            return f"{ns / scale:.3f} {unit}"
    return f"{ns:.1f} ns"


def main():
    target = Path(sys.argv[1] if len(sys.argv) > 1 else os.environ.get("CARGO_TARGET_DIR", "target"))
    results = load(target / "criterion")
    if not results:
        sys.exit(f"no criterion results under {target / 'criterion'}")
    engines = {k[len("engines/"):]: v for k, v in results.items() if k.startswith("engines/")}
    if engines:
        print("engines: one simulated second of `sine`, dt = 1e-3 (1000 steps)")
        for id_, (slope, median) in sorted(engines.items()):
            print(f"  {id_:20} {fmt(slope):>12} [{fmt(median)}]  per step {fmt(slope / STEPS)}")
        for engine in ("rapier", "mujoco"):
            h, r = engines.get(f"{engine}/harness"), engines.get(f"{engine}/raw")
            if h and r:
                ratio = h[0] / r[0]
                print(f"  {engine} harness / raw = {ratio:.3f} [{h[1] / r[1]:.3f}]"
                      f" (target <= 1.10: {'holds' if ratio <= 1.10 else 'fails'})")
        rk4, mj = engines.get("analytic/rk4"), engines.get("mujoco/raw")
        if rk4 and mj:
            ratio = rk4[0] / mj[0]
            print(f"  analytic/rk4 / mujoco/raw = {ratio:.3f} [{rk4[1] / mj[1]:.3f}]"
                  f" (target <= 0.05: {'holds' if ratio <= 0.05 else 'fails'})")
    scaling = {k[len("scaling/"):]: v for k, v in results.items() if k.startswith("scaling/")}
    if scaling:
        print("scaling: cost per simulated second of `sine` against dt")
        by_engine = {}
        for id_, (slope, _) in scaling.items():
            engine, dt = id_.rsplit("/", 1)
            by_engine.setdefault(engine, []).append((float(dt), slope))
        for engine, rows in sorted(by_engine.items()):
            rows.sort(reverse=True)
            cells = "  ".join(f"dt={dt:g}: {fmt(s)} ({fmt(s * dt)}/step)" for dt, s in rows)
            print(f"  {engine:18} {cells}")
    parallel = {k[len("parallel/"):]: v for k, v in results.items() if k.startswith("parallel/")}
    if parallel:
        print("parallel: 8 independent 1 s runs (start included), rayon pool of 1 and 2 threads")
        for engine in sorted({k.rsplit("/", 1)[0] for k in parallel}):
            one, two = parallel.get(f"{engine}/1-thread"), parallel.get(f"{engine}/2-threads")
            if one and two:
                print(f"  {engine:18} 1 thread {fmt(one[0])}, 2 threads {fmt(two[0])},"
                      f" speed-up {one[0] / two[0]:.2f}")


if __name__ == "__main__":
    main()
