#!/usr/bin/env python3
"""Compare irs's kinematics and signed distances with rai's (`robotic` from PyPI) on one scene.

Usage: python3 benches/geometry.py [--configs 10000] [--repeats 2000] [--venv DIR] [--no-rai]

1. Builds `examples/geom_bench` in release mode (CARGO_TARGET_DIR is respected).
2. Makes a venv (default: ~/.cache/irs-rai-venv) and installs `robotic` and numpy into it, unless
   it is there already; rai needs liblapack3 (`apt-get install liblapack3`). `--no-rai` skips
   rai and reports irs alone.
3. Exports the bundled handover Panda (a 7-joint chain with the gripper marker) and the whole
   serving scene (n=1 member: furniture, item, tray, goal region, the PR2 with its collision
   shapes) to rai's `.g` format from the irs frame tree, so both libraries load the same
   primitive model.
4. Draws --configs random Panda configurations inside the joint limits (seed 1), then times, in
   one process each: irs's pose and position/orientation Jacobian of `panda_gripper` at every
   configuration (best of 20 passes), and rai's `setJointState` + `eval(FS.position)` +
   `eval(FS.quaternion)` per configuration; rai's per-call Python overhead is measured with a
   no-op call (`getJointDimension`) and reported beside it.
5. Checks pose agreement (position, quaternion up to sign, position Jacobian) between the two.
6. Times all signed distances of the serving scene at its start: irs's every checked pair, and
   rai's `computeCollisions` + `getCollisions` over the same shapes.

Prints a table (the figures of docs/benchmarks.md, "Geometry") and exits 1 if the poses disagree
by more than 1e-9.
"""

import argparse
import json
import math
import os
import random
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HANDOVER = ("domains/handover/domain.irsd", "domains/handover/handover.irsp")
SERVING = ("domains/serving/domain.irsd", "domains/serving/serving.irsp")

RAI_SIDE = r'''
import json, sys, time
import numpy as np
try:
    from robotic import ry
except ImportError:  # robotic 0.4.2 wheels export the bindings at the top level
    import robotic as ry

mode, g_file, frame, configs_path, out_path, repeats = sys.argv[1:7]
C = ry.Config()
C.addFile(g_file)
overhead_calls = 100000
start = time.perf_counter()
for _ in range(overhead_calls):
    C.getJointDimension()
noop = (time.perf_counter() - start) / overhead_calls
if mode == "kinematics":
    configs = np.loadtxt(configs_path, ndmin=2)
    rows = []
    start = time.perf_counter()
    for q in configs:
        C.setJointState(q)
        y, J = C.eval(ry.FS.position, [frame])
        r, _ = C.eval(ry.FS.quaternion, [frame])
        rows.append(np.concatenate([y, r, np.asarray(J).reshape(-1)]))
    seconds = time.perf_counter() - start
    np.savetxt(out_path, np.array(rows), fmt="%.17e")
    print(json.dumps({"seconds": seconds, "per_config_us": seconds / len(configs) * 1e6,
                      "calls_per_config": 3, "noop_us": noop * 1e6, "joints": C.getJointNames()}))
else:
    n = int(repeats)
    start = time.perf_counter()
    for _ in range(n):
        C.computeCollisions()
        pairs = C.getCollisions(1e6)
    seconds = (time.perf_counter() - start) / n
    # The same pairs irs checks, one distance each (rai's shape frames are FRAME_shape0).
    checked = json.load(open(configs_path))
    names = [[a + "_shape0", b + "_shape0"] for a, b, _ in checked]
    rounds = max(1, n // 10)
    start = time.perf_counter()
    for _ in range(rounds):
        values = [C.eval(ry.FS.negDistance, pair)[0][0] for pair in names]
    each = (time.perf_counter() - start) / rounds
    worst = max(abs(-v - d) for v, (_, _, d) in zip(values, checked))
    print(json.dumps({"per_scene_us": seconds * 1e6, "calls_per_scene": 2, "noop_us": noop * 1e6,
                      "pairs": len(pairs), "same_pairs_us": each * 1e6, "same_pairs": len(names),
                      "max_distance_difference": worst}))
'''


def cargo_target():
    return os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))


def build():
    subprocess.run(["cargo", "build", "--release", "--example", "geom_bench"], cwd=ROOT, check=True)
    return os.path.join(cargo_target(), "release", "examples", "geom_bench")


def bench(binary, *args):
    return subprocess.run([binary, *args], cwd=ROOT, check=True, capture_output=True, text=True).stdout


def venv_python(venv):
    python = os.path.join(venv, "bin", "python")
    if not os.path.exists(python):
        subprocess.run([sys.executable, "-m", "venv", venv], check=True)
    probe = subprocess.run([python, "-c", "import robotic, numpy"], capture_output=True)
    if probe.returncode != 0:
        subprocess.run([python, "-m", "pip", "install", "-q", "robotic", "numpy"], check=True)
    return python


def panda_limits(g_text):
    """The joint limits of the exported Panda, in file (= joint) order."""
    limits = []
    for line in g_text.splitlines():
        if "joint:" in line and "limits:" in line:
            inside = line.split("limits:")[1].split("[")[1].split("]")[0]
            lo, hi = (float(v) for v in inside.split(","))
            limits.append((lo, hi))
    return limits


def compare(ours_path, rai_path):
    """The largest position, quaternion and Jacobian differences over all configurations."""
    worst = [0.0, 0.0, 0.0]
    with open(ours_path) as ours, open(rai_path) as rai:
        for a_line, b_line in zip(ours, rai):
            a = [float(v) for v in a_line.split()]
            b = [float(v) for v in b_line.split()]
            worst[0] = max(worst[0], max(abs(x - y) for x, y in zip(a[:3], b[:3])))
            sign = 1.0 if sum(x * y for x, y in zip(a[3:7], b[3:7])) >= 0 else -1.0
            worst[1] = max(worst[1], max(abs(x - sign * y) for x, y in zip(a[3:7], b[3:7])))
            worst[2] = max(worst[2], max(abs(x - y) for x, y in zip(a[7:], b[7:])))
    return worst


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configs", type=int, default=10000)
    parser.add_argument("--repeats", type=int, default=2000)
    parser.add_argument("--venv", default=os.path.expanduser("~/.cache/irs-rai-venv"))
    parser.add_argument("--no-rai", action="store_true")
    args = parser.parse_args()

    binary = build()
    work = tempfile.mkdtemp(prefix="irs-geometry-")
    panda_g = os.path.join(work, "panda.g")
    serving_g = os.path.join(work, "serving.g")
    bench(binary, "export", *HANDOVER, "panda", panda_g)
    bench(binary, "export", *SERVING, "all", serving_g)
    with open(panda_g) as f:
        limits = panda_limits(f.read())
    rng = random.Random(1)
    configs = os.path.join(work, "configs.txt")
    with open(configs, "w") as f:
        for _ in range(args.configs):
            f.write(" ".join(repr(rng.uniform(lo, hi)) for lo, hi in limits) + "\n")
    ours_out = os.path.join(work, "irs.txt")
    ours = json.loads(bench(binary, "kinematics", *HANDOVER, "panda", "panda_gripper", configs, ours_out))
    dist = json.loads(bench(binary, "distances", *SERVING, "all", str(args.repeats)))
    pairs_path = os.path.join(work, "pairs.json")
    with open(pairs_path, "w") as f:
        json.dump(dist["distances"], f)

    print(f"scene files in {work}")
    print(f"Panda gripper pose + Jacobian ({ours['variables']} joints), {args.configs} configurations:")
    print(f"  irs:  {ours['per_call_us']:.3f} us per configuration (best of {ours['best_of']} passes)")
    print(f"Serving scene (n=1) at its start, {dist['pairs']} checked pairs:")
    print(f"  irs:  {dist['all_us']:.2f} us for all signed distances; "
          f"{dist['near_0.1_us']:.2f} us for the {dist['near_pairs']} pairs within 0.1 m (broad phase)")
    if args.no_rai:
        return 0
    python = venv_python(args.venv)
    side = os.path.join(work, "rai_side.py")
    with open(side, "w") as f:
        f.write(RAI_SIDE)
    rai_out = os.path.join(work, "rai.txt")
    run = lambda *a: json.loads(subprocess.run([python, side, *a], check=True, capture_output=True, text=True).stdout.splitlines()[-1])
    rai = run("kinematics", panda_g, "panda_gripper", configs, rai_out, "0")
    rai_dist = run("distances", serving_g, "", pairs_path, "", str(args.repeats))
    net = rai["per_config_us"] - rai["calls_per_config"] * rai["noop_us"]
    print(f"  rai:  {rai['per_config_us']:.3f} us per configuration ({rai['calls_per_config']} calls), "
          f"no-op call {rai['noop_us']:.3f} us, net of overhead {net:.3f} us")
    net_d = rai_dist["per_scene_us"] - rai_dist["calls_per_scene"] * rai_dist["noop_us"]
    print(f"  rai:  {rai_dist['per_scene_us']:.2f} us for computeCollisions + getCollisions "
          f"({rai_dist['pairs']} pairs its FCL broad phase reports), net of overhead {net_d:.2f} us")
    net_s = rai_dist["same_pairs_us"] - rai_dist["same_pairs"] * rai_dist["noop_us"]
    print(f"  rai:  {rai_dist['same_pairs_us']:.2f} us for the same {rai_dist['same_pairs']} pairs "
          f"(one eval(FS.negDistance) each), net of overhead {net_s:.2f} us; "
          f"max distance difference to irs {rai_dist['max_distance_difference']:.2e} m")
    worst = compare(ours_out, rai_out)
    print(f"agreement (max abs difference): position {worst[0]:.2e}, quaternion {worst[1]:.2e}, "
          f"position Jacobian {worst[2]:.2e}")
    return 0 if max(worst) <= 1e-9 else 1


if __name__ == "__main__":
    sys.exit(main())
