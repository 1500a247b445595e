#!/usr/bin/env python3
"""Times `irsc cpg` on the three bundled tasks: the whole bundled dataset with reference effort.

For each `--jobs` value the script runs the three generations back to back, `--repeat` times,
and reports the wall time of the whole dataset (best and median of the repeats), each task's
time, irsc's peak resident memory (the largest of the three processes, from wait4's rusage)
and whether every file equals the committed dataset byte for byte.

    python3 benches/cpg.py                      # --jobs 1 and 2, 5 repeats
    python3 benches/cpg.py --jobs 2 --repeat 10 --markdown target/bench-cpg.md

There is no peer to run on the same input: no other tool generates counterfactual plan pairs,
and the reference implementation (rai, KOMO) has no driver and hard-coded paths. Its documented
cost is one geometric optimisation per plan with a 400 s budget each.
"""

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TASKS = ["serving", "pouring", "handover"]


def build(target_dir):
    subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    return Path(target_dir) / "release" / "irsc"


def run(irsc, task, jobs, out):
    args = [str(irsc), "cpg", f"domains/{task}/domain.irsd", f"domains/{task}/{task}.irsp",
            "-o", str(out), "--force", "--jobs", str(jobs)]
    start = time.perf_counter()
    child = subprocess.Popen(args, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(child.pid, 0)
    seconds = time.perf_counter() - start
    stderr = child.stderr.read().decode() if child.stderr else ""
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"irsc cpg {task} failed: {stderr}")
    # ru_maxrss is in KiB on Linux.
    return seconds, usage.ru_maxrss / 1024


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--irsc", help="the irsc binary (default: build it in release mode)")
    parser.add_argument("--jobs", default="1,2", help="comma-separated --jobs values (default 1,2)")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--markdown", help="also write the table to this file")
    args = parser.parse_args()

    target = os.environ.get("CARGO_TARGET_DIR", str(ROOT / "target"))
    irsc = Path(args.irsc) if args.irsc else build(target)
    load = os.getloadavg()
    lines = [
        f"irsc cpg, bundled dataset (225 scenarios), {os.cpu_count()} cores, "
        f"load average {load[0]:.2f} at the start",
        "",
        "| --jobs | dataset best (s) | dataset median (s) | serving (s) | pouring (s) | handover (s) | peak RSS (MiB) | equals committed |",
        "|---|---|---|---|---|---|---|---|",
    ]
    with tempfile.TemporaryDirectory(prefix="irs-bench-cpg-") as tmp:
        for jobs in [int(j) for j in args.jobs.split(",")]:
            totals, per_task, peak, same = [], {t: [] for t in TASKS}, 0.0, True
            for _ in range(args.repeat):
                total = 0.0
                for task in TASKS:
                    out = Path(tmp) / f"{task}-{jobs}.jsonl"
                    seconds, rss = run(irsc, task, jobs, out)
                    total += seconds
                    per_task[task].append(seconds)
                    peak = max(peak, rss)
                    committed = ROOT / "domains" / task / "data" / f"{task}.jsonl"
                    same = same and out.read_bytes() == committed.read_bytes()
                totals.append(total)
            medians = [statistics.median(per_task[t]) for t in TASKS]
            lines.append(
                f"| {jobs} | {min(totals):.2f} | {statistics.median(totals):.2f} | "
                + " | ".join(f"{m:.2f}" for m in medians)
                + f" | {peak:.0f} | {'yes' if same else 'NO'} |"
            )
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if args.markdown:
        Path(args.markdown).parent.mkdir(parents=True, exist_ok=True)
        Path(args.markdown).write_text(text)


if __name__ == "__main__":
    main()
