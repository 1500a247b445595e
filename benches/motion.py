#!/usr/bin/env python3
"""Compare irs's trajectory optimiser with rai's KOMO (`robotic` from PyPI) on identical NLPs.

Usage: python3 benches/motion.py [--repeats 10] [--venv DIR] [--no-rai]

1. Builds `examples/motion` and `examples/geom_bench` in release mode (CARGO_TARGET_DIR is
   respected).
2. Exports the serving scene (first member: the PR2, the tables, obj0, the tray) to rai's `.g`
   format with geom_bench (the export benches/geometry.py uses); the bodies a problem adds (the
   path's pillar) are appended to the file as boxes.
3. For each problem of benches/motion/ (pick_place.json: the two-keyframe pick-and-place of obj0
   from the kitchen counter onto the kitchen table; path.json: 40 slices of the PR2's base
   around a pillar), solves it --repeats times with irs (median time) and builds the same NLP in
   rai from the same JSON: the same active joints, slices, order and slice duration, the start
   held constant as the initial guess, and each term as the rai feature with the same values
   (joints: FS.qItself; joint_limits: FS.jointLimits; position: FS.position; distance:
   FS.negDistance with target -margin; above: FS.positionDiff's z row, sign turned; inside: two
   FS.positionRel terms with ± scale rows; upright: FS.vectorZ with target e_z; a stable switch:
   KOMO's addModeSwitch(SY.stableZero), which adds the pose's order-1 equality of scale 10 irs
   spells out), solved --repeats times by ry.NLP_Solver (median time).
4. Measures both final trajectories with irs's independent checker (`motion check`) on the
   same terms, so cost and violation are computed one way for both.

Prints one row per problem: both times, the ratio rai/irs, both final costs and largest
violations, and rai's own eq/ineq/sos figures. Exits 1 if a solve failed.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

# The rai venv (robotic and numpy from PyPI) and the cargo target folder, as the geometry
# benchmark makes and finds them: both scripts share one venv.
from geometry import cargo_target, venv_python

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SERVING = ("domains/serving/domain.irsd", "domains/serving/serving.irsp")
PROBLEMS = ["pick_place", "path"]

RAI_SIDE = r'''
import json, sys, time
import numpy as np
import robotic as ry

g_file, spec_file, repeats, out_path = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
spec = json.load(open(spec_file))

def joint_frame(name):
    robot, var = name.split(".", 1)
    return robot + ".base" if var in ("base_x", "base_y", "base_theta") else var

def shape(frame):
    return frame + "_shape0"

active = []
for name in spec["active"]:
    f = joint_frame(name)
    if f not in active:
        active.append(f)

def times(term):
    # Slice s is time s + 1 with one slice per phase; a range over every slice is [].
    if "slices" not in term:
        return []
    first, last = term["slices"]
    return [first / per + 1.0 / per, last / per + 1.0 / per] if first != last else [first / per + 1.0 / per]

def build():
    C = ry.Config()
    C.addFile(g_file)
    C.selectJoints(active)
    T = spec["slices"]
    global per
    per = T if T > 2 else 1
    phases = T / per
    order = max([t.get("order", 0) for t in spec["terms"]] + [1 if spec.get("switches") else 0])
    komo = ry.KOMO(C, phases, per, order, False)
    for sw in spec.get("switches", []):
        komo.addModeSwitch([sw["slice"] / per + 1.0 / per, -1.], ry.SY.stableZero, [sw["parent"], sw["child"]], True)
    for t in spec["terms"]:
        kind = {"sos": ry.OT.sos, "eq": ry.OT.eq, "ineq": ry.OT.ineq}[t["kind"]]
        f = t["feature"]
        s = t.get("scale", 1.0)
        target = t.get("target", [])
        o = t.get("order", 0)
        ty = f["type"]
        if ty == "joints":
            komo.addObjective(times(t), ry.FS.qItself, [], kind, [s], target, o)
        elif ty == "joint_limits":
            komo.addObjective(times(t), ry.FS.jointLimits, [], kind, [s], [], o)
        elif ty == "position":
            komo.addObjective(times(t), ry.FS.position, [f["frame"]], kind, [s], target, o)
        elif ty == "distance":
            komo.addObjective(times(t), ry.FS.negDistance, [shape(f["a"]), shape(f["b"])], kind, [s],
                              [-f.get("margin", 0.0)], o)
        elif ty == "above":
            # top(support) - bottom(object) = -(z_o - z_s - (h_o + h_s) / 2)
            h = heights[f["object"]] / 2 + heights[f["support"]] / 2
            komo.addObjective(times(t), ry.FS.positionDiff, [f["object"], f["support"]], kind,
                              np.array([[0., 0., -s]]), [0., 0., h], o)
        elif ty == "inside":
            hx, hy = [v / 2 - f.get("margin", 0.0) for v in sizes[f["support"]][:2]]
            pair = [f["object"], f["support"]]
            komo.addObjective(times(t), ry.FS.positionRel, pair, kind, np.array([[s, 0., 0.], [0., s, 0.]]), [hx, hy, 0.], o)
            komo.addObjective(times(t), ry.FS.positionRel, pair, kind, np.array([[-s, 0., 0.], [0., -s, 0.]]), [-hx, -hy, 0.], o)
        elif ty == "upright":
            komo.addObjective(times(t), ry.FS.vectorZ, [f["frame"]], kind, [s], [0., 0., 1.], o)
        else:
            raise SystemExit("no rai counterpart for " + ty)
    return komo

sizes = {}
heights = {}
for line in open(g_file):
    if "_shape0" in line and "size:" in line:
        name = line.split("_shape0")[0]
        size = [float(v) for v in line.split("size: [")[1].split("]")[0].split(",")]
        sizes[name] = size
        heights[name] = size[2] if "shape: box" in line else 0.0

seconds = []
for _ in range(repeats):
    komo = build()
    start = time.perf_counter()
    ret = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    seconds.append(time.perf_counter() - start)
path = komo.getPath()
np.savetxt(out_path, np.asarray(path).reshape(spec["slices"], -1), fmt="%.17e")
print(json.dumps({"seconds_median": sorted(seconds)[len(seconds) // 2], "eq": ret.eq, "ineq": ret.ineq,
                  "sos": ret.sos, "feasible": bool(ret.feasible), "evals": ret.evals}))
'''


def build():
    subprocess.run(["cargo", "build", "--release", "--example", "motion", "--example", "geom_bench"], cwd=ROOT, check=True)
    examples = os.path.join(cargo_target(), "release", "examples")
    return os.path.join(examples, "motion"), os.path.join(examples, "geom_bench")


def run(*args):
    return json.loads(subprocess.run(list(args), cwd=ROOT, check=True, capture_output=True, text=True).stdout.splitlines()[-1])


def q7(at):
    return "[{:e}, {:e}, {:e}, 1, 0, 0, 0]".format(*at)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=10)
    parser.add_argument("--venv", default=os.path.expanduser("~/.cache/irs-rai-venv"))
    parser.add_argument("--no-rai", action="store_true")
    args = parser.parse_args()

    motion, geom_bench = build()
    work = tempfile.mkdtemp(prefix="irs-motion-")
    scene_g = os.path.join(work, "serving.g")
    subprocess.run([geom_bench, "export", *SERVING, "all", scene_g], cwd=ROOT, check=True)
    python = None if args.no_rai else venv_python(args.venv)
    side = os.path.join(work, "rai_side.py")
    with open(side, "w") as f:
        f.write(RAI_SIDE)
    failed = False
    print(f"scene files in {work}")
    print("| problem | irs time | rai time | rai / irs | irs cost | rai cost | irs violation | rai violation |")
    print("|---|---|---|---|---|---|---|---|")
    for name in PROBLEMS:
        spec_path = os.path.join(ROOT, "benches", "motion", name + ".json")
        spec = json.load(open(spec_path))
        ours = run(motion, "solve", *SERVING, spec_path, "-", str(args.repeats))
        failed |= ours["termination"] != "converged"
        ours_violation = max(ours["eq_max"], ours["ineq_max"])
        if python is None:
            print(f"| {name} | {ours['seconds_median'] * 1e3:.1f} ms | – | – | {ours['cost']:.4f} | – | {ours_violation:.1e} | – |")
            continue
        g_file = os.path.join(work, name + ".g")
        with open(scene_g) as f, open(g_file, "w") as out:
            out.write(f.read())
            for body in spec.get("bodies", []):
                out.write(f"{body['name']} {{ X: {q7(body['at'])} }}\n")
                size = ", ".join(f"{v:e}" for v in body["size"])
                out.write(f"{body['name']}_shape0 ({body['name']}) {{ Q: [0, 0, 0, 1, 0, 0, 0], shape: box, size: [{size}], contact: 1 }}\n")
        path_file = os.path.join(work, name + ".rai.txt")
        rai = run(python, side, g_file, spec_path, str(args.repeats), path_file)
        theirs = run(motion, "check", *SERVING, spec_path, "-", path_file)
        rai_violation = max(theirs["eq_max"], theirs["ineq_max"])
        ratio = rai["seconds_median"] / ours["seconds_median"]
        print(f"| {name} | {ours['seconds_median'] * 1e3:.2f} ms | {rai['seconds_median'] * 1e3:.2f} ms | {ratio:.2f} | "
              f"{ours['cost']:.4f} | {theirs['cost']:.4f} | {ours_violation:.1e} | {rai_violation:.1e} |")
        done = ours["work"]
        print(f"    irs: {ours['termination']}, {done['inner']} steps, {done['qps']} QPs "
              f"({done['factorisations']} LDL factorisations, {done['interior_points']} by the interior point), "
              f"{done['evaluations']} evaluations; "
              f"rai: feasible {rai['feasible']}, {rai['evals']} evaluations, its own eq {rai['eq']:.1e}, "
              f"ineq {rai['ineq']:.1e}, sos {rai['sos']:.4f}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
