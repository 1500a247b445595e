#!/usr/bin/env python3
"""Times `irsc cpg` on the three bundled tasks: the whole bundled dataset with reference effort.

For each `--jobs` value the script runs the three generations back to back, `--repeat` times,
and reports the wall time of the whole dataset (best and median of the repeats), each task's
time, irsc's peak resident memory (the largest of the three processes, from wait4's rusage)
and whether every file equals the committed dataset byte for byte.

    python3 benches/cpg.py                      # --jobs 1 and 2, 5 repeats
    python3 benches/cpg.py --jobs 2 --repeat 10 --markdown target/bench-cpg.md
    python3 benches/cpg.py --peer               # and Fast Downward on the same scenarios

No other tool generates counterfactual plan pairs, and the reference implementation (rai, KOMO)
has no driver and hard-coded paths; its documented cost is one geometric optimisation per plan
with a 400 s budget each. With `--peer` the script measures, in the same run, the part of the
work a classical planner can do on the same input: Fast Downward (`astar(blind())`, optimal like
breadth-first search; the venv of planners.py, created if missing) solves every scenario's plain
problem, exported by `irsc pddl export --all-members` — one of the two plans per scenario that
`irsc cpg` computes (the reference's baseline: the shortest plan in the same world). Each run is
its own process, one at a time; the script reports the summed wall time and Fast Downward's own
summed "Planner time", the largest peak RSS, and the ratio of irsc cpg's time to each.
"""

import argparse
import os
import re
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


def peer(irsc, tmp, venv):
    """Fast Downward on every exported bundled member: (wall s, planner s, peak MiB, solved, total)."""
    sys.path.insert(0, str(ROOT / "benches"))
    import planners  # the venv, the export and the run helpers are planners.py's

    tools, versions = planners.ensure_venv(venv)
    tasks = planners.export_tasks(str(irsc), str(Path(tmp) / "export"), None)
    wall = planner = peak = 0.0
    solved = 0
    for index, task in enumerate(tasks):
        rundir = Path(tmp) / "fd" / str(index)
        rundir.mkdir(parents=True)
        command = [tools["python"], tools["fast-downward"], "--plan-file", str(rundir / "plan"),
                   task["domain_file"], task["problem_file"], "--search", "astar(blind())"]
        start = time.perf_counter()
        child = subprocess.Popen(command, cwd=rundir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        output = child.stdout.read().decode() if child.stdout else ""
        _, status, usage = os.wait4(child.pid, 0)
        wall += time.perf_counter() - start
        peak = max(peak, usage.ru_maxrss / 1024)
        solved += int(os.waitstatus_to_exitcode(status) == 0 and (rundir / "plan").exists())
        planner += sum(float(t) for t in re.findall(r"Planner time: ([0-9.]+)s", output))
    return wall, planner, peak, solved, len(tasks), versions.get("fast-downward")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--irsc", help="the irsc binary (default: build it in release mode)")
    parser.add_argument("--jobs", default="1,2", help="comma-separated --jobs values (default 1,2)")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--markdown", help="also write the table to this file")
    parser.add_argument("--peer", action="store_true", help="also run Fast Downward on the exported scenarios")
    parser.add_argument("--venv", default=str(ROOT / "target" / "bench-venv"), help="the peers' venv (planners.py's)")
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
    best = {}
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
            best[jobs] = statistics.median(totals)
            lines.append(
                f"| {jobs} | {min(totals):.2f} | {statistics.median(totals):.2f} | "
                + " | ".join(f"{m:.2f}" for m in medians)
                + f" | {peak:.0f} | {'yes' if same else 'NO'} |"
            )
        if args.peer:
            wall, planner, peak, solved, total, version = peer(irsc, tmp, args.venv)
            lines += [
                "",
                f"Fast Downward {version}, astar(blind()), the plain problem of each scenario, one process each:",
                "",
                "| solved | wall, summed (s) | planner time, summed (s) | peak RSS (MiB) | irsc cpg median / FD wall | irsc cpg median / FD planner time |",
                "|---|---|---|---|---|---|",
                f"| {solved}/{total} | {wall:.2f} | {planner:.2f} | {peak:.0f} | "
                + ", ".join(f"{best[j] / wall:.2f} (--jobs {j})" for j in sorted(best))
                + " | "
                + ", ".join(f"{best[j] / planner:.2f} (--jobs {j})" for j in sorted(best) if planner > 0)
                + " |",
            ]
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if args.markdown:
        Path(args.markdown).parent.mkdir(parents=True, exist_ok=True)
        Path(args.markdown).write_text(text)


if __name__ == "__main__":
    main()
