#!/usr/bin/env python3
"""Compare two builds of irs on the same inputs in one run, interleaved: a refactoring's speed check.

Usage:
  python3 benches/compare_builds.py check --old OLD_IRSC --new NEW_IRSC [--rules 10000] [--runs 10]
  python3 benches/compare_builds.py plan --old OLD_IPC_RUN --new NEW_IPC_RUN [--limit 10]
                                         [--search gbfs] [--heuristic hff] [--seconds 10] [DOMAIN ...]

`check` writes the bundled serving task plus a generated file of clean rules (the generator of
benches/check_bench.py) and times `irsc check` on it, alternating old and new `--runs` times each.
`plan` runs `examples/ipc_run` (build it with `cargo build --release --example ipc_run`, at each
commit) on the first `--limit` problems of each IPC domain under ../shared/benchmarks/ipc, old and
new alternately per problem; it reports whether both builds print the same outcome, cost, number
of expanded nodes, ground actions and facts (equal counts mean the same search), and the time
ratios. Times are whole-process wall times; peak memory is each child's ru_maxrss from os.wait4.
Only the standard library is used.
"""

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "benches"))

import check_bench  # noqa: E402  (the rule generator lives there)


def run(command, timeout=None):
    """One child process: (seconds, exit code, stdout)."""
    start = time.perf_counter()
    child = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    try:
        out, _ = child.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        child.kill()
        out, _ = child.communicate()
    # communicate() reaps the child, so its own peak memory is measured by a separate run (peak()).
    return time.perf_counter() - start, child.returncode, out


def peak(command):
    """Peak RSS (KiB) of one run of `command`, measured with os.wait4 on that child alone."""
    pid = os.fork()
    if pid == 0:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        try:
            os.execv(command[0], command)
        finally:
            os._exit(127)
    _, _, usage = os.wait4(pid, 0)
    return usage.ru_maxrss


def ratio_line(name, old, new):
    return f"{name}: old median {statistics.median(old) * 1000:.1f} ms, new median {statistics.median(new) * 1000:.1f} ms, new/old {statistics.median(new) / statistics.median(old):.3f}"


def task_folder(strip_effort, rules_text):
    """The bundled serving task and the rule file in a new temporary folder; `strip_effort`
    drops the domain's `effort ROLE` clauses for a build older than that clause."""
    task_dir = os.path.join(ROOT, "domains", "serving")
    work = tempfile.mkdtemp(prefix="irs-compare-check-")
    for name in os.listdir(task_dir):
        if name.endswith((".irsd", ".irsp")):
            with open(os.path.join(task_dir, name), encoding="utf-8") as handle:
                text = handle.read()
            if strip_effort and name.endswith(".irsd"):
                text = "".join(line for line in text.splitlines(True) if not line.lstrip().startswith("effort "))
            with open(os.path.join(work, name), "w", encoding="utf-8") as handle:
                handle.write(text)
    with open(os.path.join(work, "generated.irs"), "w", encoding="utf-8") as handle:
        handle.write(rules_text)
    return work


def compare_check(args):
    rules_text = check_bench.generate_clean_serving_rules(args.rules, args.seed)
    folders = {"old": task_folder(args.old_without_effort, rules_text), "new": task_folder(False, rules_text)}
    try:
        times = {"old": [], "new": []}
        codes = {"old": set(), "new": set()}
        outputs = {"old": set(), "new": set()}
        for _ in range(args.runs):
            for side in ("old", "new"):
                seconds, code, out = run([getattr(args, side), "check", folders[side]])
                times[side].append(seconds)
                codes[side].add(code)
                # The folder's name is in the output; compare what follows it.
                outputs[side].add(out.replace(folders[side].encode(), b"DIR"))
        peaks = {side: peak([getattr(args, side), "check", folders[side]]) for side in ("old", "new")}
    finally:
        for folder in folders.values():
            shutil.rmtree(folder, ignore_errors=True)
    print(f"irsc check, bundled serving task + {args.rules} generated clean rules, {args.runs} runs each, interleaved")
    print(ratio_line("check", times["old"], times["new"]))
    print(f"peak RSS: old {peaks['old'] / 1024:.1f} MiB, new {peaks['new'] / 1024:.1f} MiB, new/old {peaks['new'] / peaks['old']:.3f}")
    same = outputs["old"] == outputs["new"] and codes["old"] == codes["new"]
    print(f"exit codes old {sorted(codes['old'])}, new {sorted(codes['new'])}; same output: {same}")
    if not same:
        for side in ("old", "new"):
            print(f"--- {side} output (first 600 bytes)")
            print(next(iter(outputs[side]))[:600].decode("utf-8", "replace"))
    return 0


def compare_plan(args):
    root = os.environ.get("IPC_ROOT", os.path.join(ROOT, "..", "shared", "benchmarks", "ipc"))
    domains = args.domains or sorted(d for d in os.listdir(root) if os.path.isdir(os.path.join(root, d)))
    times = {"old": [], "new": []}
    ratios = []
    same = 0
    budget = 0
    differ = []
    for domain in domains:
        folder = os.path.join(root, domain)
        problems = sorted(p for p in os.listdir(folder) if p.endswith(".pddl") and "domain" not in p)
        for problem in problems[: args.limit]:
            result = {}
            for side in ("old", "new"):
                command = [getattr(args, side), os.path.join(folder, "domain.pddl"), os.path.join(folder, problem),
                           args.search, args.heuristic, str(args.seconds)]
                seconds, _, out = run(command, timeout=args.seconds + 20)
                fields = out.decode("utf-8", "replace").strip().split("\t")
                # outcome, cost, expanded, grounding s, search s, ground actions, facts
                result[side] = (seconds, fields)
            old, new = result["old"][1], result["new"][1]
            if old[:1] == ["budget"] and new[:1] == ["budget"]:
                # A time budget ends the search after a machine-dependent number of expansions:
                # only the outcome and the ground task can be compared, and the time is the budget.
                budget += 1
                if old[5:7] != new[5:7]:
                    differ.append((domain, problem, old, new))
                continue
            key = lambda f: f[:3] + f[5:7]
            if key(old) == key(new):
                same += 1
            else:
                differ.append((domain, problem, old, new))
            for side in ("old", "new"):
                times[side].append(result[side][0])
            ratios.append(result["new"][0] / result["old"][0])
    total = same + budget + len(differ)
    print(f"examples/ipc_run {args.search}+{args.heuristic}, {args.seconds} s, first {args.limit} problems of {len(domains)} domains: {total} problems, old and new alternately")
    print(f"same outcome, cost, expanded, actions and facts: {same}/{total - budget}; out of budget in both (same ground task: compared by outcome): {budget}")
    for domain, problem, old, new in differ:
        print(f"  differs: {domain}/{problem}: old {old}, new {new}")
    if ratios:
        print(f"total time over the {len(ratios)} problems that ended within the budget: old {sum(times['old']):.2f} s, new {sum(times['new']):.2f} s, new/old {sum(times['new']) / sum(times['old']):.3f}")
        print(f"median per-problem new/old: {statistics.median(ratios):.3f} (min {min(ratios):.3f}, max {max(ratios):.3f})")
    return 0 if not differ else 1


def main():
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="mode", required=True)
    check = sub.add_parser("check")
    check.add_argument("--old", required=True)
    check.add_argument("--new", required=True)
    check.add_argument("--rules", type=int, default=10000)
    check.add_argument("--runs", type=int, default=10)
    check.add_argument("--seed", type=int, default=0)
    check.add_argument("--old-without-effort", action="store_true",
                       help="drop the domain's `effort` clauses for the old build (older than that clause)")
    plan = sub.add_parser("plan")
    plan.add_argument("--old", required=True)
    plan.add_argument("--new", required=True)
    plan.add_argument("--limit", type=int, default=10)
    plan.add_argument("--search", default="gbfs")
    plan.add_argument("--heuristic", default="hff")
    plan.add_argument("--seconds", type=float, default=10)
    plan.add_argument("domains", nargs="*")
    args = parser.parse_args()
    return compare_check(args) if args.mode == "check" else compare_plan(args)


if __name__ == "__main__":
    sys.exit(main())
