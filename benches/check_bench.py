#!/usr/bin/env python3
"""Benchmark `irsc check` on a generated file of N rules against a bundled domain.

Usage: python3 benches/check_bench.py [--rules 10000] [--runs 10] [--mode clean|random] [--irsc PATH]

It builds irsc in release mode (unless --irsc is given), writes a temporary folder holding the
task's domain and problem files plus a generated rule file, runs `irsc check` on it --runs times
and prints the median, min and max wall time and the peak resident memory of the child process.
As a baseline in the same run it also times `irsc check` on the folder without the rule file, so
the cost attributable to the rules is visible. Only the standard library is used.
"""

import argparse
import os
import random
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def domain_vocabulary(domain_text, problem_texts):
    """Predicates with parameter types, typed names (constants and objects) and auxiliaries."""
    supertypes = {}
    for match in re.finditer(r"^type\s+([A-Za-z_][\w-]*)\s*(?::([^#\n]*))?", domain_text, re.M):
        supers = [t.strip() for t in (match.group(2) or "").split(",") if t.strip()]
        supertypes[match.group(1)] = supers

    def ancestors(ty):
        seen, stack = set(), [ty]
        while stack:
            current = stack.pop()
            if current not in seen:
                seen.add(current)
                stack.extend(supertypes.get(current, []))
        return seen

    predicates = []
    for match in re.finditer(r"^predicate\s+([A-Za-z_][\w-]*)\s*\(([^)]*)\)", domain_text, re.M):
        params = [p.split(":")[1].strip() for p in match.group(2).split(",") if ":" in p]
        predicates.append((match.group(1), params))
    typed = re.findall(r"^constant\s+([A-Za-z_][\w-]*)\s*:\s*([\w-]+)", domain_text, re.M)
    for text in problem_texts:
        # Plain (non-templated) objects only: templated names differ between members.
        typed += re.findall(r"^object\s+([A-Za-z_][\w-]*)\s*:\s*([\w-]+)\s*$", text, re.M)
    names_by_type = {}
    for name, ty in typed:
        for ancestor in ancestors(ty):
            names_by_type.setdefault(ancestor, []).append(name)
    auxiliaries = re.findall(r"^auxiliary\s+([A-Za-z_][\w-]*)\s*\(", domain_text, re.M)
    constants = [name for name, _ in typed]
    return predicates, names_by_type, constants, auxiliaries


def generate_rules(n_rules, domain_name, predicates, names_by_type, constants, auxiliaries, seed):
    """A rule file of n_rules type-correct rules with 1-4 conjuncts each, mixing every feature kind."""
    rng = random.Random(seed)
    item_type = "item" if "item" in names_by_type or any(p == "item" for _, ps in predicates for p in ps) else None
    lines = [f"rules generated for {domain_name}", ""]
    for index in range(n_rules):
        conjuncts = []
        for _ in range(rng.randint(1, 4)):
            kind = rng.random()
            if kind < 0.6 and predicates:
                pred, params = rng.choice(predicates)
                args = ", ".join(rng.choice(names_by_type.get(ty, []) + ["_"]) for ty in params)
                qualifier = rng.choice(["init", "goal"])
                literal = f"{qualifier} {pred}({args})"
                conjuncts.append(f"not {literal}" if rng.random() < 0.2 else literal)
            elif kind < 0.8 and item_type:
                conjuncts.append(f"count(o: {item_type}) >= {rng.randint(1, 5)}")
            elif kind < 0.9 and len(constants) >= 2:
                a, b = rng.sample(constants, 2)
                conjuncts.append(f"distance({a}, {b}) < {rng.randint(1, 50) / 10}")
            else:
                conjuncts.append(f"misplaced > {rng.randint(0, 4)}")
        verdict = rng.choice(["use", "avoid"])
        aux = rng.choice(auxiliaries)
        lines.append(f"rule r{index}: {verdict} {aux}")
        lines.append("  when " + " and ".join(conjuncts))
        lines.append(f"  confidence {rng.randint(1, 1000) / 1000}")
        lines.append(f"  support {rng.randint(0, 200)}")
        lines.append(f"  source bench dataset \"generated\" seed {seed}")
        lines.append("")
    return "\n".join(lines)


def generate_clean_serving_rules(n_rules, seed):
    """10,000 realistic rules for the serving family: each holds on some members, none subsumes another.

    Every rule asks about the goal region, where the tray starts and how many items there are (the
    features learned serving rules use), plus a distance bound that is true on every member and
    differs from rule to rule, so no rule's conjuncts are a subset of another's. A learned rule set
    looks like this: check-clean, so the timing measures checking rather than printing warnings.
    """
    rng = random.Random(seed)
    goals = ["kitchen_counter_goal", "kitchen_goal", "dining_goal"]
    tables = ["kitchen_counter", "kitchen_table", "dining_table"]
    lines = ["rules generated for serving", ""]
    for index in range(n_rules):
        bound = 5 + index / 10000
        lines.append(f"rule r{index}: {rng.choice(['use', 'avoid'])} tray")
        lines.append(
            f"  when goal on({rng.choice(goals)}, _) and init on({rng.choice(tables)}, tray)"
            f" and count(o: item) >= {rng.randint(1, 5)} and distance(kitchen_counter, dining_table) < {bound}"
        )
        lines.append(f"  confidence {rng.randint(1, 1000) / 1000}")
        lines.append(f"  support {rng.randint(0, 200)}")
        lines.append(f"  source bench dataset \"generated\" seed {seed}")
        lines.append("")
    return "\n".join(lines)


def timed_runs(command, runs):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        completed = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        times.append(time.perf_counter() - start)
    # ru_maxrss of the children is the peak over every child so far, in KiB on Linux.
    peak_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return times, peak_kib, completed


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--rules", type=int, default=10000)
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--task", default="serving")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--irsc")
    parser.add_argument(
        "--mode",
        choices=["clean", "random"],
        default="clean",
        help="clean: realistic check-clean serving rules; random: random conjunctions (many warnings)",
    )
    args = parser.parse_args()

    irsc = args.irsc
    if irsc is None:
        subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
        irsc = os.path.join(ROOT, "target", "release", "irsc")

    task_dir = os.path.join(ROOT, "domains", args.task)
    with open(os.path.join(task_dir, "domain.irsd"), encoding="utf-8") as handle:
        domain_text = handle.read()
    domain_name = re.search(r"^domain\s+(\S+)", domain_text, re.M).group(1)
    problem_texts = []
    for name in sorted(os.listdir(task_dir)):
        if name.endswith(".irsp"):
            with open(os.path.join(task_dir, name), encoding="utf-8") as handle:
                problem_texts.append(handle.read())
    predicates, names_by_type, constants, auxiliaries = domain_vocabulary(domain_text, problem_texts)

    work = tempfile.mkdtemp(prefix="irs-check-bench-")
    try:
        for name in os.listdir(task_dir):
            if name.endswith((".irsd", ".irsp")):
                shutil.copy(os.path.join(task_dir, name), work)
        baseline_times, _, _ = timed_runs([irsc, "check", work], args.runs)

        if args.mode == "clean":
            rules_text = generate_clean_serving_rules(args.rules, args.seed)
        else:
            rules_text = generate_rules(args.rules, domain_name, predicates, names_by_type, constants, auxiliaries, args.seed)
        rule_path = os.path.join(work, "generated.irs")
        with open(rule_path, "w", encoding="utf-8") as handle:
            handle.write(rules_text)
        times, peak_kib, completed = timed_runs([irsc, "check", work], args.runs)
        json_run = subprocess.run([irsc, "--format", "json", "check", work], stdout=subprocess.PIPE)
        n_diags = json_run.stdout.count(b'"code"')
    finally:
        shutil.rmtree(work, ignore_errors=True)

    print(f"task {args.task}, {args.mode} rules: {args.rules} rules, {len(rules_text) / 1e6:.2f} MB, {args.runs} runs, exit code {completed.returncode}, {n_diags} diagnostics")
    print(f"domain+problem only : median {statistics.median(baseline_times) * 1000:.1f} ms")
    print(
        f"with the rule file  : median {statistics.median(times) * 1000:.1f} ms"
        f" (min {min(times) * 1000:.1f}, max {max(times) * 1000:.1f}), peak RSS {peak_kib / 1024:.1f} MiB"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
