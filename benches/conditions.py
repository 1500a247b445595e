#!/usr/bin/env python3
"""Would richer rule conditions lift the accuracy of threshold rules on the bundled data?

Usage: python3 benches/conditions.py [--venv DIR] [--seeds K]

Issue 13's ORS target (pooled held-out accuracy >= 0.963) is not met by rules of the thesis'
form, thresholds on single features (docs/benchmarks.md, "Rule learning: ORS against RRL, CARL
and scikit-learn"). A label is the sign of a difference of two efforts, both sums of distances,
so two richer condition forms suggest themselves. This script measures, before any of them is
built into the rule language, whether they would help at all: scikit-learn's decision tree (a
learner of threshold conjunctions; depth 3 stands for short rules) and logistic regression are
trained on four feature sets of every bundled row, each a set of conditions a rule could test:

- `conditions`: the rows' rule-condition features only (`init …`, `goal …` but not the export
  vocabulary's `goal at …`, `count(…)`, `distance(…)`), the features ORS learns from;
- `+aggregates`: with, for every type T of the other objects, the sum, mean and maximum over the
  member's items (`obj<i>` in serving and handover, `glass<i>` in pouring) of the distance from
  the item to the objects of T (the goal regions `*_goal` are one type): the condition form
  `sum(o: item, x: T) distance(o, x) > v`;
- `+differences`: with `distance(a, b) − distance(c, d)` for every pair of distance features of
  the row: the form `distance(a, b) > distance(c, d) + v`;
- `+both`.

A number a row lacks is −1 (every distance is positive, so a tree can split it off); booleans
are 0/1. Protocol: per task, K seeds (default 5) of stratified 5-fold cross-validation (fewer
folds where a label has fewer rows: handover), pooled over tasks as right test rows over test
rows. The venv (default target/bench-learn-venv, the one benches/learn.py makes) gets
scikit-learn if it lacks it; the script re-runs itself in it.
"""

import argparse
import itertools
import json
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TASKS = ["serving", "pouring", "handover"]
CONDITION = re.compile(r"^(init |goal (?!at )|count\(|distance\()")
DISTANCE = re.compile(r"^distance\((\w+), (\w+)\)$")
ITEM = re.compile(r"^(obj|glass)\d+$")


def object_type(name):
    """The type an aggregate groups the other end of a distance by: goal regions are one type
    (their names differ between members), every other object a type of its own."""
    return "region" if name.endswith("_goal") else name


def features(row, aggregates, differences):
    out = {}
    for name, value in row["features"].items():
        if CONDITION.match(name) and isinstance(value, (bool, int, float)):
            out[name] = float(value)
    distances = [(n, v) for n, v in out.items() if n.startswith("distance(")]
    if aggregates:
        groups = {}
        for name, value in distances:
            a, b = DISTANCE.match(name).groups()
            for item, other in ((a, b), (b, a)):
                if ITEM.match(item) and not ITEM.match(other):
                    groups.setdefault(object_type(other), []).append(value)
        for kind, values in groups.items():
            out[f"sum(item, {kind})"] = sum(values)
            out[f"mean(item, {kind})"] = sum(values) / len(values)
            out[f"max(item, {kind})"] = max(values)
    if differences:
        for (a, x), (b, y) in itertools.combinations(distances, 2):
            out[f"{a} - {b}"] = x - y
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--venv", default=str(ROOT / "target" / "bench-learn-venv"))
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--inside", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if not args.inside:
        sys.path.insert(0, str(ROOT / "benches"))
        from learn import ensure_venv

        python = ensure_venv(args.venv)
        raise SystemExit(subprocess.run([python, __file__, "--inside", "--seeds", str(args.seeds)]).returncode)

    import numpy as np
    from sklearn.linear_model import LogisticRegression
    from sklearn.model_selection import StratifiedKFold
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler
    from sklearn.tree import DecisionTreeClassifier

    models = {
        "decision tree": lambda: DecisionTreeClassifier(random_state=0),
        "tree, depth 3": lambda: DecisionTreeClassifier(random_state=0, max_depth=3),
        "logistic regression": lambda: make_pipeline(StandardScaler(), LogisticRegression(max_iter=1000)),
    }
    sets = {
        "conditions": (False, False),
        "+aggregates": (True, False),
        "+differences": (False, True),
        "+both": (True, True),
    }
    print("| features | columns (serving / pouring / handover) | " + " | ".join(models) + " |")
    print("|---|---|" + "---|" * len(models))
    for label, (aggregates, differences) in sets.items():
        right = {m: 0 for m in models}
        seen = {m: 0 for m in models}
        per_task = {m: [] for m in models}
        columns = []
        for task in TASKS:
            rows = [json.loads(line) for line in open(ROOT / "domains" / task / "data" / f"{task}.jsonl")]
            rows = [r for r in rows if r["label"] is not None]
            table = [features(r, aggregates, differences) for r in rows]
            names = sorted(set().union(*table))
            columns.append(len(names))
            x = np.array([[f.get(n, -1.0) for n in names] for f in table])
            y = np.array([r["label"] for r in rows])
            folds = min(5, int(np.bincount(y).min()))
            for model, make in models.items():
                task_right = task_seen = 0
                for seed in range(args.seeds):
                    for train, test in StratifiedKFold(folds, shuffle=True, random_state=seed).split(x, y):
                        fitted = make().fit(x[train], y[train])
                        task_right += int((fitted.predict(x[test]) == y[test]).sum())
                        task_seen += len(test)
                right[model] += task_right
                seen[model] += task_seen
                per_task[model].append(task_right / task_seen)
        cells = [
            f"{right[m] / seen[m]:.3f} ({' / '.join(f'{a:.3f}' for a in per_task[m])})" for m in models
        ]
        print(f"| {label} | {' / '.join(map(str, columns))} | " + " | ".join(cells) + " |")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
