#!/usr/bin/env python3
"""CARL's default model against the paper's size: accuracy, training time, peak memory.

Usage: python3 benches/carl.py [--seed S] [--split TRAIN,VAL] [--paper-steps N]
                               [--tasks T,...] [--sizes default,paper,untrained] [--carl-train PATH]

For each bundled task, `examples/carl_train DATA S TRAIN,VAL [DIM HEADS STEPS BATCH ANCHORS]`
builds the table and the stratified split exactly as `irsc learn` does and trains CARL twice:

1. the default model (`learn::carl::Params::default()`: d = 8 in 2 heads, 50 steps of 100
   samples, 200 anchors), what `irsc learn --learner carl` trains;
2. the paper's size (`Params::paper()`: d = 512 in 8 heads, 1000 steps of 1000 samples, 5000
   anchors); `--paper-steps N` trains it for N steps instead of 1000 (the table says so), since
   a step at d = 512 takes seconds without a tuned GEMM;
3. a control: the default size with 0 steps, the untrained network's confidences, which shows
   how much of the accuracy the training adds.

Each run's training seconds (training alone), peak RSS (wait4's rusage of the child), the
samples the sampler drew, the first and last step's loss, the number of rules, and the accuracy
on the training, validation and left-over (test) rows. The default split 0.6,0.2 leaves 0.2 of
each label's rows as test rows, which CARL never sees (nor does it choose anything on the
validation rows). carl_train is built in release mode unless given.
"""

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TASKS = ["serving", "pouring", "handover"]


def say(message):
    print(message, file=sys.stderr, flush=True)


def build():
    say("building examples/carl_train (cargo build --release)")
    subprocess.run(["cargo", "build", "--release", "--quiet", "--example", "carl_train"], cwd=ROOT, check=True)
    target = Path(os.environ.get("CARGO_TARGET_DIR") or ROOT / "target")
    return str(target / "release" / "examples" / "carl_train")


def measured(argv):
    """(parsed JSON line, wall s, peak RSS MiB) of one child, run from a fresh helper process so
    that the children's rusage is this child's alone."""
    helper = (
        "import resource, subprocess, sys, time, json\n"
        "s = time.perf_counter()\n"
        "c = subprocess.run(sys.argv[1:], capture_output=True, text=True)\n"
        "w = time.perf_counter() - s\n"
        "u = resource.getrusage(resource.RUSAGE_CHILDREN)\n"
        "print(json.dumps({'rc': c.returncode, 'out': c.stdout, 'err': c.stderr, 'wall': w, 'rss': u.ru_maxrss / 1024}))\n"
    )
    child = subprocess.run([sys.executable, "-c", helper, *argv], capture_output=True, text=True, check=True)
    result = json.loads(child.stdout)
    if result["rc"] != 0:
        raise SystemExit(f"error: {' '.join(argv)} exited {result['rc']}:\n{result['err']}")
    return json.loads(result["out"]), result["wall"], result["rss"]


def fmt(v, digits=3):
    return "-" if v is None else f"{v:.{digits}f}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--split", default="0.6,0.2")
    parser.add_argument("--paper-steps", type=int, default=1000)
    parser.add_argument("--tasks", default=",".join(TASKS))
    parser.add_argument("--sizes", default="default,paper,untrained")
    parser.add_argument("--carl-train")
    args = parser.parse_args()
    carl_train = args.carl_train or build()
    known = {
        "default": ("default (d 8, 2 heads, 50 steps of 100, 200 anchors)", []),
        "paper": (f"paper (d 512, 8 heads, {args.paper_steps} steps of 1000, 5000 anchors)",
                  ["512", "8", str(args.paper_steps), "1000", "5000"]),
        "untrained": ("untrained (d 8, 2 heads, 0 steps, 200 anchors)", ["8", "2", "0", "100", "200"]),
    }
    sizes = [known[name] for name in args.sizes.split(",")]
    print(f"seed {args.seed}, split {args.split}")
    print()
    print("| task | model | relations | samples | train (s) | peak RSS (MiB) | loss first → last | rules | train / val / test acc |")
    print("|---|---|---|---|---|---|---|---|---|")
    pooled = {name: [0, 0] for name, _ in sizes}
    for task in args.tasks.split(","):
        data = ROOT / "domains" / task / "data" / f"{task}.jsonl"
        for name, extra in sizes:
            say(f"{task}: {name}")
            result, _, rss = measured([carl_train, str(data), str(args.seed), args.split, *extra])
            test_rows = result["test_rows"]
            if result["test"] is not None:
                pooled[name][0] += result["test"] * test_rows
                pooled[name][1] += test_rows
            print(
                f"| {task} | {name} | {result['relations']} | {result['samples']} | {fmt(result['seconds'], 2)} | {fmt(rss, 0)} "
                f"| {fmt(result['first_loss'])} → {fmt(result['last_loss'])} | {result['rules']} "
                f"| {fmt(result['train'])} / {fmt(result['validation'])} / {fmt(result['test'])} |",
                flush=True,
            )
    print()
    for name, (right, rows) in pooled.items():
        if rows:
            print(f"pooled test accuracy, {name}: {right / rows:.3f} ({rows} rows)")


if __name__ == "__main__":
    main()
