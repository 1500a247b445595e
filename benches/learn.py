#!/usr/bin/env python3
"""RRL's training time, peak memory and accuracy beside scikit-learn's decision tree; ORS's
held-out accuracy, pooled over the three tasks, beside RRL, CARL and scikit-learn's decision tree
and gradient boosting on the same repeated splits.

Usage: python3 benches/learn.py [--rows N] [--seed S] [--split TRAIN,VAL] [--venv DIR]
                                [--irsc PATH --rrl-train PATH --ors-train PATH] [--out DIR]
                                [--seeds K] [--ors-split TRAIN,VAL] [--only ors|rrl]

ORS (the second table; `--only ors` runs it alone): the bundled data has 45, 165 and 15 rows,
so one split's test rows (9, 33 and 3 at 0.6,0.2) say little; the figure is pooled over the
three tasks and K seeds (default 5, as the thesis' five seeds): for each seed and task,
`examples/ors_train DATA SEED TRAIN,VAL SPLIT.tsv` trains ORS, RRL and CARL on the split
`irsc learn` makes and counts each one's right test rows, and scikit-learn's
`DecisionTreeClassifier(random_state=0)`, `GradientBoostingClassifier(random_state=0)` and a
`LogisticRegression()` on standardised columns (scikit-learn's defaults) are fitted on the same
split's training and validation rows (all rows ORS sees: its β splits draw
from both; the baselines need no validation of their own) and scored on the same test rows.
Pooled accuracy is the sum of right test rows over the sum of test rows. It also reports, per
task, the rules and conditions of the committed rules/<task>.irs (ORS at seed 0, default split),
the wall time and peak RSS of one `irsc learn --learner ors` on all three tasks, and the longest
combination search (ors_train's whole `ors::train` less its pool).

For each dataset (the three bundled tasks and a synthetic serving dataset of --rows rows,
10,000 by default), in the same run:

1. `irsc learn DATA --learner rrl --seed S --split TRAIN,VAL -o FILE --format json`: the whole
   command's wall time and peak RSS (from wait4's rusage), the rules it wrote and its accuracy
   per split (its JSON summary);
2. `examples/rrl_train DATA S TRAIN,VAL SPLIT.tsv`: the same table, split and training as
   `irsc learn` (the library's `learn::split::stratified`), timed around `rrl::train` alone, and
   the accuracy of the model on the rows the split leaves over (test); it writes every row's id
   and split;
3. `irsc cpg export DATA --to csv`, then scikit-learn's `DecisionTreeClassifier(random_state=0)`
   fitted on the CSV's training rows (the ids of SPLIT.tsv) in a child process of the venv's
   Python: fit time, its peak RSS, accuracy on the training, validation and test rows.

The decision tree reads every feature column of the CSV (facts as 0/1, numbers with NaN where a
row lacks them, which scikit-learn's trees accept since 1.3); not the efforts, the ITE or the
label. The default split 0.6,0.2 leaves 0.2 of each label's rows as test rows, which neither
learner sees (RRL picks its epoch on the validation rows).

The synthetic dataset copies bundled serving rows (drawn with the seed) with every distance
scaled by a factor in [0.8, 1.2] and the label flipped with probability 0.05: rows in the row
schema (docs/reference/dataset.md) that `irsc learn` checks against the bundled serving task,
whose labels no learner can predict beyond about 0.95.

The venv (default target/bench-learn-venv) is created if missing and gets scikit-learn from
PyPI at the pinned version. irsc and rrl_train are built in release mode unless given.
"""

import argparse
import json
import os
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TASKS = ["serving", "pouring", "handover"]
PEERS = {"scikit-learn": "1.9.1"}


def say(message):
    print(message, file=sys.stderr, flush=True)


def ensure_venv(venv):
    python = os.path.join(venv, "bin", "python")
    if not os.path.exists(python):
        say(f"creating the virtual environment {venv}")
        subprocess.run([sys.executable, "-m", "venv", venv], check=True)
    listed = subprocess.run([python, "-m", "pip", "list", "--format=json"], capture_output=True, text=True)
    have = {p["name"].lower(): p["version"] for p in json.loads(listed.stdout or "[]")}
    missing = [f"{name}=={version}" for name, version in PEERS.items() if have.get(name) != version]
    if missing:
        say(f"installing {' '.join(missing)} into {venv}")
        subprocess.run([python, "-m", "pip", "install", "--quiet", *missing], check=True)
    return python


def build():
    say("building irsc, examples/rrl_train and examples/ors_train (cargo build --release)")
    subprocess.run(["cargo", "build", "--release", "--quiet", "--bin", "irsc", "--example", "rrl_train", "--example", "ors_train"],
                   cwd=ROOT, check=True)
    target = Path(os.environ.get("CARGO_TARGET_DIR") or ROOT / "target")
    release = target / "release"
    return str(release / "irsc"), str(release / "examples" / "rrl_train"), str(release / "examples" / "ors_train")


def run(argv):
    """Runs a child to completion; returns (stdout, wall seconds)."""
    start = time.perf_counter()
    child = subprocess.run(argv, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if child.returncode != 0:
        raise SystemExit(f"error: {' '.join(argv)} exited {child.returncode}:\n{child.stderr}")
    return child.stdout, wall


def measured(argv):
    """(stdout, wall s, peak RSS MiB) of one child, run from a fresh helper process: the
    children's rusage is the maximum over every child waited for, so each measured one needs a
    parent of its own."""
    helper = (
        "import os, resource, subprocess, sys, time, json\n"
        "s = time.perf_counter()\n"
        "c = subprocess.run(sys.argv[1:], capture_output=True, text=True)\n"
        "w = time.perf_counter() - s\n"
        "u = resource.getrusage(resource.RUSAGE_CHILDREN)\n"
        "print(json.dumps({'rc': c.returncode, 'out': c.stdout, 'err': c.stderr, 'wall': w, 'rss': u.ru_maxrss / 1024}))\n"
    )
    out, _ = run([sys.executable, "-c", helper, *argv])
    result = json.loads(out)
    if result["rc"] != 0:
        raise SystemExit(f"error: {' '.join(argv)} exited {result['rc']}:\n{result['err']}")
    return result["out"], result["wall"], result["rss"]


def synthesise(path, n, seed):
    template = [json.loads(line) for line in open(ROOT / "domains/serving/data/serving.jsonl")]
    template = [row for row in template if row["label"] is not None]
    rng = random.Random(seed)
    with open(path, "w") as out:
        for i in range(n):
            row = json.loads(json.dumps(rng.choice(template)))
            row["id"] = f"{row['id']},copy={i}"
            row["seq"] = i
            for name, value in row["features"].items():
                if name.startswith("distance(") and isinstance(value, float):
                    row["features"][name] = value * rng.uniform(0.8, 1.2)
            label = row["label"] if rng.random() >= 0.05 else 1 - row["label"]
            row["label"] = label
            row["ite"] = -1.0 if label == 1 else 1.0
            row["effort_with"] = row["effort_without"] + row["ite"]
            out.write(json.dumps(row, separators=(",", ":")) + "\n")


CSV_ROWS = r"""
import csv, json, math, sys, time
import numpy as np
data, ids = sys.argv[1], sys.argv[2]
part = dict(line.rstrip("\n").split("\t") for line in open(ids))
with open(data, newline="") as f:
    reader = csv.reader(f)
    header = next(reader)
    rows = list(reader)
first, last = header.index("task") + 1, header.index("effort_without")
x = np.array([[float(v) if v != "" else math.nan for v in r[first:last]] for r in rows])
y = np.array([int(r[header.index("label")]) for r in rows])
which = np.array([part.get(r[0], "none") for r in rows])
"""

TREE = CSV_ROWS + r"""
from sklearn.tree import DecisionTreeClassifier
start = time.perf_counter()
tree = DecisionTreeClassifier(random_state=0).fit(x[which == "train"], y[which == "train"])
fit = time.perf_counter() - start
acc = lambda p: float((tree.predict(x[which == p]) == y[which == p]).mean()) if (which == p).any() else None
print(json.dumps({"fit": fit, "train": acc("train"), "validation": acc("validation"), "test": acc("test"),
                  "leaves": int(tree.get_n_leaves()), "columns": last - first}))
"""


PEER_FITS = CSV_ROWS + r"""
from sklearn.ensemble import GradientBoostingClassifier
from sklearn.linear_model import LogisticRegression
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.tree import DecisionTreeClassifier
seen, test = (which == "train") | (which == "validation"), which == "test"
out = {}
models = [
    ("tree", DecisionTreeClassifier(random_state=0)),
    ("boosting", GradientBoostingClassifier(random_state=0)),
    # scikit-learn's defaults (C = 1, L2) on standardised columns; no parameter was tuned.
    ("logistic", make_pipeline(StandardScaler(), LogisticRegression(max_iter=10000))),
]
for name, model in models:
    # Gradient boosting and logistic regression take no NaN: a missing distance is -1 (every
    # distance is >= 0).
    xs = x if name == "tree" else np.nan_to_num(x, nan=-1.0)
    if len(set(y[seen])) < 2:
        predicted = np.full(test.sum(), y[seen][0])
    else:
        predicted = model.fit(xs[seen], y[seen]).predict(xs[test])
    out[name] = int((predicted == y[test]).sum())
out["test_rows"] = int(test.sum())
print(json.dumps(out))
"""


def count_rules(path):
    """Rules and conditions (top-level `and`-joined conditions of `when`) of a rule file."""
    rules = conditions = 0
    for line in open(path):
        if line.startswith("rule "):
            rules += 1
        elif line.startswith("  when "):
            body = line[len("  when "):].strip()
            conditions += 0 if body == "true" else body.count(" and ") + 1
        elif line.startswith("    and "):
            # The formatter breaks a long conjunction before each further `and`.
            conditions += line.count(" and ")
    return rules, conditions


def ors_table(args, irsc, ors_train, python, work):
    seeds = list(range(args.seeds))
    learners = ["ORS", "RRL", "CARL", "decision tree", "gradient boosting", "logistic regression"]
    keys = {"ORS": "test_right", "RRL": "rrl_test_right", "CARL": "carl_test_right"}
    right = {l: {t: 0 for t in TASKS} for l in learners}
    rows = {t: 0 for t in TASKS}
    search = 0.0
    for seed in seeds:
        for task in TASKS:
            data = ROOT / f"domains/{task}/data/{task}.jsonl"
            stem = work / "ors" / f"{task}-{seed}"
            stem.mkdir(parents=True, exist_ok=True)
            say(f"ors: {task} seed {seed}")
            line, _ = run([ors_train, str(data), str(seed), args.ors_split, str(stem / "split.tsv")])
            got = json.loads(line)
            search = max(search, got["seconds"] - got["pool_seconds"])
            for learner, key in keys.items():
                right[learner][task] += got[key]
            run([irsc, "cpg", "export", str(data), "--to", "csv", "-o", str(stem / "data.csv"), "--force"])
            peers, _ = run([python, "-c", PEER_FITS, str(stem / "data.csv"), str(stem / "split.tsv")])
            peers = json.loads(peers)
            if peers["test_rows"] != got["test_rows"]:
                raise SystemExit(f"error: {task} seed {seed}: the peers saw {peers['test_rows']} test rows, ors_train {got['test_rows']}")
            right["decision tree"][task] += peers["tree"]
            right["gradient boosting"][task] += peers["boosting"]
            right["logistic regression"][task] += peers["logistic"]
            rows[task] += got["test_rows"]
    say("ors: irsc learn --learner ors on the three tasks")
    datas = [str(ROOT / f"domains/{t}/data/{t}.jsonl") for t in TASKS]
    _, wall, rss = measured([irsc, "learn", *datas, "--learner", "ors", "--out-dir", str(work / "ors" / "learnt"), "--force"])
    total = sum(rows.values())
    lines = [
        f"| learner | pooled test accuracy | {' | '.join(TASKS)} |",
        "|---|---|" + "---|" * len(TASKS),
    ]
    for learner in learners:
        per = " | ".join(f"{right[learner][t] / rows[t]:.3f}" for t in TASKS)
        lines.append(f"| {learner} | {sum(right[learner].values()) / total:.3f} ({sum(right[learner].values())}/{total}) | {per} |")
    lines += ["", "| task | rules/<task>.irs rules | conditions | test rows (all seeds) |", "|---|---|---|---|"]
    for task in TASKS:
        r, c = count_rules(ROOT / f"rules/{task}.irs")
        lines.append(f"| {task} | {r} | {c} | {rows[task]} |")
    lines.append(f"\n`irsc learn --learner ors` on the three tasks: {wall:.2f} s wall, peak RSS {rss:.1f} MiB; "
                 f"longest combination search {search:.3f} s; seeds {seeds[0]}..{seeds[-1]}, split {args.ors_split}")
    return lines


def fmt(v, digits=3):
    return "–" if v is None else f"{v:.{digits}f}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rows", type=int, default=10_000, help="rows of the synthetic dataset")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--split", default="0.6,0.2")
    parser.add_argument("--venv", default=str(ROOT / "target" / "bench-learn-venv"))
    parser.add_argument("--irsc")
    parser.add_argument("--rrl-train")
    parser.add_argument("--ors-train")
    parser.add_argument("--out", help="keep the learnt files, exports and splits here")
    parser.add_argument("--seeds", type=int, default=5, help="seeds of the ORS comparison's repeated splits")
    parser.add_argument("--ors-split", default="0.6,0.2")
    parser.add_argument("--only", choices=["ors", "rrl"], help="run one of the two tables")
    args = parser.parse_args()
    python = ensure_venv(args.venv)
    given = args.irsc and args.rrl_train and args.ors_train
    irsc, rrl_train, ors_train = (args.irsc, args.rrl_train, args.ors_train) if given else build()
    work = Path(args.out or tempfile.mkdtemp(prefix="irs-bench-learn-"))
    work.mkdir(parents=True, exist_ok=True)
    versions = subprocess.run([python, "-c", "import sklearn, numpy; print(sklearn.__version__, numpy.__version__)"],
                              capture_output=True, text=True).stdout.split()
    machine = (f"scikit-learn {versions[0] if versions else '?'}, numpy {versions[1] if len(versions) > 1 else '?'}; "
               f"{os.cpu_count()} cores")
    if args.only != "rrl":
        print("\n".join(ors_table(args, irsc, ors_train, python, work)))
        print(f"{machine}, load average {os.getloadavg()[0]:.2f} at the end\n")
    if args.only == "ors":
        return
    synthetic = work / "synthetic" / "serving.jsonl"
    synthetic.parent.mkdir(exist_ok=True)
    synthesise(synthetic, args.rows, args.seed)
    datasets = [(t, ROOT / f"domains/{t}/data/{t}.jsonl") for t in TASKS] + [(f"synthetic serving ({args.rows:,})", synthetic)]
    lines = [
        f"| dataset | rows | RRL inputs | `irsc learn` (s) | its peak RSS (MiB) | `rrl::train` (s) | rules | RRL train / val / test acc | tree fit (s) | tree peak RSS (MiB) | tree leaves | tree train / val / test acc |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, data in datasets:
        say(f"{name}: irsc learn")
        stem = work / name.split()[0]
        stem.mkdir(exist_ok=True)
        out, wall, rss = measured([irsc, "learn", str(data), "--learner", "rrl", "--seed", str(args.seed), "--split", args.split,
                                   "-o", str(stem / "rules.irs"), "--force", "--format", "json"])
        summary = json.loads(out)["tasks"][0]
        say(f"{name}: rrl_train")
        line, _, _ = measured([rrl_train, str(data), str(args.seed), args.split, str(stem / "split.tsv")])
        rrl = json.loads(line)
        if rrl["rules"] < summary["rules"]:
            raise SystemExit(f"error: {name}: rrl_train learnt {rrl['rules']} rules, irsc learn wrote {summary['rules']}")
        for part in ("train", "validation"):
            if summary[part]["accuracy"] is not None and abs(summary[part]["accuracy"] - rrl[part]) > 1e-12:
                raise SystemExit(f"error: {name}: rrl_train and irsc learn disagree on the {part} accuracy")
        say(f"{name}: cpg export and the decision tree")
        run([irsc, "cpg", "export", str(data), "--to", "csv", "-o", str(stem / "data.csv"), "--force"])
        tree_out, _, tree_rss = measured([python, "-c", TREE, str(stem / "data.csv"), str(stem / "split.tsv")])
        tree = json.loads(tree_out)
        lines.append(
            f"| {name} | {rrl['rows']:,} | {rrl['inputs']} | {wall:.3f} | {rss:.1f} | {rrl['seconds']:.3f} | {summary['rules']} "
            f"| {fmt(rrl['train'])} / {fmt(rrl['validation'])} / {fmt(rrl['test'])} | {tree['fit']:.3f} | {tree_rss:.1f} "
            f"| {tree['leaves']} | {fmt(tree['train'])} / {fmt(tree['validation'])} / {fmt(tree['test'])} |"
        )
    print("\n".join(lines))
    print(f"\nseed {args.seed}, split {args.split}; {machine}, load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
