#!/usr/bin/env python3
"""irs's LGP bounds against rai's own skeleton solver (`robotic` from PyPI) on the same plan.

Usage: python3 benches/lgp.py [--repeats 5] [--steps 20] [--rai-collisions 10] [--venv DIR]

For the first members of serving (one item on the kitchen counter, the goal region beside it, the
tray on the counter) and pouring (one glass, the pitcher), with strategy `never` (pick and place; pick and fill) and, for
serving, `always` (the item onto the tray, the tray carried; pouring's `always` pours, which no
rai skeleton symbol expresses), in one run:

1. irs: `irsc plan --strategy S --motion --steps T --format json`, --repeats times. It reports
   each bound's solve time (`timing`, summed over the plans LGP ran on, which the table counts), the accepted plan and the largest violation of the path
   as its independent checker measures it (`violations.max`, each kind in its own unit). The
   figures are the medians of the bound times: P_seq (every keyframe jointly) and P_path (T
   slices a step, started from the P_seq keyframes), and P_pose (each switch alone), which rai's
   skeleton solver has no counterpart of. Where irs finds no checked path, the table says why
   (the first plan's rejection) and its times cover every plan it tried.
2. rai: the first plan LGP runs on (the chained symbolic plan of `irsc plan`) as a `ry.Skeleton`, rai's own translation of a skeleton into
   KOMO (the LGP tool's): a `pick g o` at phase k is `touch(g, o)` at k and `stable(g, o)` from k
   to the phase that releases o; a `place g o s`, `carry g t s` or `fill g o s` at phase k is `stableOn(s, o)`
   (resp. `t`) from k on. `getKomo_waypoints` is P_seq, `getKomo_path` with T steps per phase,
   initialised with the waypoints, is P_path; both solved by `ry.NLP_Solver`, --repeats times
   (median). Scales: length 1e-1, homing 1e-2, acceleration 1 (rai's tutorial defaults), and
   collisions --rai-collisions (default 1e1, rai's; 0 leaves collisions out, for comparing with
   an irs whose bounds have no clearance terms).

The scene is the one benches/geometry.py exports (`examples/geom_bench export`), rewritten for
rai's skeleton symbols: each body's collision box moves onto its body's frame (rai reads a
frame's own shape) and becomes an `ssBox` with a 2 mm corner radius (rai's `stableOn` requires
sphere-swept boxes). Each side's violation is its own: irs's independent checker on irs's path;
rai's solver's summed equality and inequality errors (`eq`, `ineq`) and its feasibility flag,
on rai's own terms (its `stableOn` leaves the placement free in x, y and yaw, as irs's rest-on
terms do). So the times compare the same plan, slices and scene; the violations are each
solver's statement about its own problem.
"""

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

from geometry import cargo_target, venv_python

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TASKS = {
    "serving": ("domains/serving/domain.irsd", "domains/serving/serving.irsp"),
    "pouring": ("domains/pouring/domain.irsd", "domains/pouring/pouring.irsp"),
}
# Pouring with the pitcher is left out: its `pour` (the spout above the glass, tilted by 45°) has
# no rai skeleton symbol, so the two would not solve the same problem.
CASES = [("serving", "never"), ("serving", "always"), ("pouring", "never")]

RAI_SIDE = r'''
import json, sys, time
import robotic as ry

g_file, plan_file, steps, repeats, coll = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5])
plan = json.load(open(plan_file))

def skeleton():
    S = ry.Skeleton()
    held = {}
    for k, step in enumerate(plan, start=1):
        words = step.strip("()").split()
        action, args = words[0], words[1:]
        if action == "pick":
            g, o = args
            S.addEntry([float(k), float(k)], ry.SY.touch, [g, o])
            held[o] = (g, k)
        elif action in ("place", "carry", "fill"):
            g, o, s = args
            grabbed_by, since = held.pop(o)
            S.addEntry([float(since), float(k)], ry.SY.stable, [grabbed_by, o])
            S.addEntry([float(k), -1.0], ry.SY.stableOn, [s, o])
        else:
            raise SystemExit("no rai skeleton symbol for " + action)
    return S

C = ry.Config()
C.addFile(g_file)
seq, path, ways = [], [], None
for _ in range(repeats):
    komo = skeleton().getKomo_waypoints(C, 1e-1, 1e-2, coll)
    start = time.perf_counter()
    ret_seq = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    seq.append(time.perf_counter() - start)
    ways = komo.getPath_qAll()
    komo_path = skeleton().getKomo_path(C, steps, 1.0, 1e-1, 1e-2, coll)
    komo_path.initWithWaypoints(ways, 1)
    start = time.perf_counter()
    ret_path = ry.NLP_Solver(komo_path.nlp(), verbose=0).solve()
    path.append(time.perf_counter() - start)
median = lambda xs: sorted(xs)[len(xs) // 2]
print(json.dumps({
    "seq": {"seconds": median(seq), "feasible": bool(ret_seq.feasible), "eq": ret_seq.eq, "ineq": ret_seq.ineq},
    "path": {"seconds": median(path), "feasible": bool(ret_path.feasible), "eq": ret_path.eq, "ineq": ret_path.ineq,
             "slices": komo_path.getT()},
}))
'''


def build():
    subprocess.run(["cargo", "build", "--release", "--bin", "irsc", "--example", "geom_bench"], cwd=ROOT, check=True)
    release = os.path.join(cargo_target(), "release")
    return os.path.join(release, "irsc"), os.path.join(release, "examples", "geom_bench")


def rai_scene(exported):
    """The exported scene with each body's identity-placed collision box on the body's frame,
    as an ssBox (see the module doc)."""
    lines = exported.splitlines()
    own = re.compile(r"^(\w+)_shape0 \((\w+)\) \{ Q: \[0e0, 0e0, 0e0, 1e0, 0e0, 0e0, 0e0\], (.*) \}$")
    shapes = {m.group(1): m.group(3) for m in map(own.match, lines) if m and m.group(1) == m.group(2)}
    out = []
    for line in lines:
        m = own.match(line)
        if m and m.group(1) == m.group(2):
            continue
        frame = re.match(r"^(\w+) (.*)\{ (.*) \}$", line)
        if frame and frame.group(1) in shapes:
            line = f"{frame.group(1)} {frame.group(2)}{{ {frame.group(3)}, {shapes[frame.group(1)]} }}"
        out.append(line)
    text = "\n".join(out) + "\n"
    return re.sub(r"shape: box, size: \[([^\]]*)\]", lambda m: f"shape: ssBox, size: [{m.group(1)}, 2e-3]", text)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--steps", type=int, default=20)
    parser.add_argument("--rai-collisions", type=float, default=1e1,
                        help="rai's collision scale (0: none, as irs's LGP before its clearance terms)")
    parser.add_argument("--venv", default=os.path.expanduser("~/.cache/irs-rai-venv"))
    args = parser.parse_args()

    irsc, geom_bench = build()
    work = tempfile.mkdtemp(prefix="irs-lgp-")
    python = venv_python(args.venv)
    side = os.path.join(work, "rai_side.py")
    with open(side, "w") as f:
        f.write(RAI_SIDE)
    scenes = {}
    for task, files in TASKS.items():
        exported = os.path.join(work, f"{task}.g")
        subprocess.run([geom_bench, "export", *files, "all", exported], cwd=ROOT, check=True)
        scenes[task] = os.path.join(work, f"{task}-rai.g")
        with open(exported) as f, open(scenes[task], "w") as out:
            out.write(rai_scene(f.read()))
    print(f"scene files in {work}")
    print("| task, strategy | steps (plans LGP ran on) | irs outcome | irs P_pose | irs P_seq | rai waypoints | irs P_path "
          "| rai path | rai / irs (seq, path) | irs violation (checker) | rai eq / ineq (its own), feasible |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for task, strategy in CASES:
        files = TASKS[task]
        # The plan LGP runs on first: the chained symbolic plan, which rai gets too.
        symbolic = subprocess.run([irsc, "plan", *files, "--strategy", strategy, "--format", "json"], cwd=ROOT,
                                  capture_output=True, text=True)
        plan = json.loads(symbolic.stdout)["plan"]
        runs = []
        for _ in range(args.repeats):
            child = subprocess.run([irsc, "plan", *files, "--strategy", strategy, "--motion", "--steps", str(args.steps),
                                    "--format", "json"], cwd=ROOT, capture_output=True, text=True)
            if child.returncode not in (0, 3, 5):
                raise SystemExit(f"irsc plan --strategy {strategy} --motion exited {child.returncode}:\n{child.stdout[:2000]}")
            runs.append(json.loads(child.stdout))
        report = runs[0]
        med = {b: statistics.median(r["timing"][b] for r in runs) for b in ("pose", "seq", "path")}
        motion = report["motion"]
        if motion["outcome"] == "feasible":
            outcome = "feasible"
            violation = f"{report['violations']['max']:.1e}"
        else:
            first = motion["rejected"][0]
            where = f" switch {first['switch']}" if first.get("switch") else ""
            outcome = f"{motion['outcome']}: first plan's {first['bound']}{where}, `{first['term']}` {first['amount']:.1e}"
            violation = "–"
        plan_file = os.path.join(work, f"plan-{task}-{strategy}.json")
        with open(plan_file, "w") as f:
            json.dump(plan, f)
        child = subprocess.run([python, side, scenes[task], plan_file, str(args.steps), str(args.repeats),
                                str(args.rai_collisions)], capture_output=True, text=True)
        if child.returncode != 0:
            raise SystemExit(f"rai side exited {child.returncode}:\n{child.stderr[-2000:]}")
        rai = json.loads(child.stdout.splitlines()[-1])
        ms = lambda s: f"{s * 1e3:.1f} ms"
        ratio = lambda a, b: f"{a / b:.2f}" if b > 0 else "–"
        print(f"| {task}, {strategy} | {len(plan)} ({motion['plans']}) | {outcome} | {ms(med['pose'])} | {ms(med['seq'])} | "
              f"{ms(rai['seq']['seconds'])} | {ms(med['path'])} | {ms(rai['path']['seconds'])} | "
              f"{ratio(rai['seq']['seconds'], med['seq'])}, {ratio(rai['path']['seconds'], med['path'])} | {violation} | "
              f"seq {rai['seq']['eq']:.1e} / {rai['seq']['ineq']:.1e} {rai['seq']['feasible']}, "
              f"path {rai['path']['eq']:.1e} / {rai['path']['ineq']:.1e} {rai['path']['feasible']} |")
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
