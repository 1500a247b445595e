#!/usr/bin/env python3
"""Hostile inputs: each case's wall time and peak memory beside the promise of cli.md "Limits".

Usage: python3 benches/hostile.py [--irsc PATH] [--limit SECONDS] [--only NAME,...] [--markdown]

The promise (docs/reference/cli.md, "Limits"): any input file under 20 MB is read, checked and
rejected or accepted in time roughly linear in its size, under 10 s and 1 GiB on the 2-core
machine, whatever it holds. This script builds irsc in release mode (unless --irsc is given),
generates every hostile input in a temporary folder, runs one irsc command on it with a wall-time
limit (--limit, default 60 s: a case over it is killed and shown as such), and prints one row per
case: the input's size, the exit status, the seconds, the peak resident memory (os.wait4's
ru_maxrss of the child) and the bytes irsc wrote, and whether the case kept the promise.
Only the standard library is used.
"""

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PROMISE_SECONDS = 10.0
PROMISE_BYTES = 1 << 30
# "at most about a megabyte" of diagnostics per command.
PROMISE_OUTPUT = 1 << 20


def build():
    subprocess.run(["cargo", "build", "--release", "--quiet", "--bin", "irsc"], cwd=ROOT, check=True)
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    return os.path.join(target, "release", "irsc")


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as out:
        out.write(text)
    return path


def serving(dir, params):
    """The bundled serving task with its `param n in 1..5` line replaced, in its own folder."""
    with open(os.path.join(ROOT, "domains/serving/domain.irsd"), encoding="utf-8") as f:
        domain = f.read()
    with open(os.path.join(ROOT, "domains/serving/serving.irsp"), encoding="utf-8") as f:
        problem = f.read().replace("param n in 1..5", params)
    return write(os.path.join(dir, "domain.irsd"), domain), write(os.path.join(dir, "serving.irsp"), problem)


def cases(tmp):
    """(name, what it is, argv after `irsc`, the input whose size is shown)."""
    out = []

    def case(name, what, argv, sized):
        out.append((name, what, argv, sized))

    d = os.path.join(tmp, "chain")
    lines = ["domain chain", "type t0"] + [f"type t{i}: t{i - 1}" for i in range(1, 10_000)]
    lines += ["constant c: t9999", "predicate p(x: t0)"]
    chain = write(os.path.join(d, "domain.irsd"), "\n".join(lines) + "\n")
    case("type-chain", "a 10,000-deep type chain", ["check", chain], chain)

    d = os.path.join(tmp, "types")
    types = write(os.path.join(d, "domain.irsd"), "domain many\n" + "".join(f"type t{i}\n" for i in range(100_000)))
    case("type-lines", "100,000 `type` lines", ["check", types], types)

    d = os.path.join(tmp, "serving1000")
    domain, problem = serving(d, "param n in 1..1000")
    case("param-range", "serving with `param n in 1..1000`", ["check", problem], problem)
    case(
        "param-plan",
        "plan of a 3-item member of it",
        ["plan", domain, problem, "--scenario", "n=3,goal_at=dining,tray_at=counter"],
        problem,
    )

    d = os.path.join(tmp, "huge")
    domain, problem = serving(d, "param n in 1..5\nparam a in 1..1000\nparam b in 1..1000\nparam c in 1..9")
    case(
        "family-405M",
        "a 405,000,000-member family, plan --scenario of its last member",
        ["plan", domain, problem, "--scenario", "n=5,a=1000,b=1000,c=9,goal_at=dining,tray_at=dining"],
        problem,
    )

    d = os.path.join(tmp, "broken")
    item = "predicate p(x: \n"  # one broken item a line
    broken = write(os.path.join(d, "domain.irsd"), "domain broken\n" + item * (10_000_000 // len(item)))
    case("broken-10MB", "10 MB of broken items", ["check", broken], broken)

    d = os.path.join(tmp, "longline")
    long = write(os.path.join(d, "domain.irsd"), "domain long\ntype " + "a" * 5_000_000 + " ! " + "b" * 5_000_000 + "\n")
    case("long-line", "a 10 MB line with an error in its middle", ["check", long], long)

    d = os.path.join(tmp, "zero")
    os.makedirs(d, exist_ok=True)
    zero = os.path.join(d, "domain.irsd")
    os.symlink("/dev/zero", zero)
    case("dev-zero", "a domain that is a symlink to /dev/zero", ["check", zero], None)

    d = os.path.join(tmp, "sibling")
    domain, problem = serving(d, "param n in 1..5")
    write(
        os.path.join(d, "big.irsd"),
        "domain big\n" + "".join(f"predicate p{i}(x: object)\n" for i in range(700_000)),
    )
    case("big-sibling", "a problem beside a 19 MB unrelated domain", ["check", problem], os.path.join(d, "big.irsd"))

    d = os.path.join(tmp, "valid")
    valid = write(
        os.path.join(d, "domain.irsd"),
        "domain valid\ntype t\n" + "".join(f"predicate p{i}(x: t)\n" for i in range(700_000)),
    )
    case("valid-19MB", "a valid 19 MB domain (700,000 predicates)", ["check", valid], valid)

    d = os.path.join(tmp, "toolarge")
    over = write(os.path.join(d, "domain.irsd"), "domain over\n" + "# padding\n" * 2_200_000)
    case("over-limit", "a 22 MB file (over the size limit)", ["check", over], over)
    return out


def run(irsc, argv, limit):
    """(exit status or 'killed', seconds, peak RSS bytes, bytes written to stdout+stderr)."""
    with tempfile.TemporaryFile() as sink:
        start = time.monotonic()
        # close_fds=False lets subprocess use posix_spawn (vfork): a forked copy of this Python
        # process would otherwise count towards the child's ru_maxrss, which survives exec.
        child = subprocess.Popen([irsc, *argv], stdout=sink, stderr=sink, close_fds=False)
        deadline = start + limit
        status = None
        while True:
            pid, raw, usage = os.wait4(child.pid, os.WNOHANG)
            if pid:
                status = os.waitstatus_to_exitcode(raw)
                break
            if time.monotonic() > deadline:
                os.kill(child.pid, signal.SIGKILL)
                _, raw, usage = os.wait4(child.pid, 0)
                status = "killed"
                break
            time.sleep(0.01)
        seconds = time.monotonic() - start
        child.returncode = 0
        sink.seek(0, os.SEEK_END)
        written = sink.tell()
    # ru_maxrss is in kilobytes on Linux.
    return status, seconds, usage.ru_maxrss * 1024, written


def human(n):
    for unit in ["B", "KB", "MB", "GB"]:
        if n < 1024 or unit == "GB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024
    return str(n)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--irsc", help="an irsc binary (default: build the release one)")
    parser.add_argument("--limit", type=float, default=60.0, help="wall-time limit per case, seconds")
    parser.add_argument("--only", help="comma-separated case names")
    parser.add_argument("--markdown", action="store_true", help="print the table as markdown")
    parser.add_argument("--generate", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.generate:
        json.dump(cases(args.generate), sys.stdout)
        return
    irsc = os.path.abspath(args.irsc) if args.irsc else build()
    tmp = tempfile.mkdtemp(prefix="irs-hostile-")
    failed = 0
    try:
        rows = []
        only = set(args.only.split(",")) if args.only else None
        # The inputs are generated by a child process: ru_maxrss survives fork and exec, so a
        # parent that had held the 10 MB texts would count towards every irsc run's peak.
        listing = subprocess.run(
            [sys.executable, os.path.abspath(__file__), "--generate", tmp], check=True, capture_output=True, text=True
        )
        for name, what, argv, sized in json.loads(listing.stdout):
            if only and name not in only:
                continue
            status, seconds, rss, written = run(irsc, argv, args.limit)
            kept = status != "killed" and seconds < PROMISE_SECONDS and rss < PROMISE_BYTES and written < PROMISE_OUTPUT
            failed += not kept
            size = human(os.path.getsize(sized)) if sized else "unbounded"
            rows.append((name, what, size, str(status), f"{seconds:.2f}", human(rss), human(written), "yes" if kept else "NO"))
            if not args.markdown:
                print(f"{name:12} {size:>9} exit {status!s:>6} {seconds:7.2f} s {human(rss):>9} out {human(written):>9}  promise {'kept' if kept else 'BROKEN'}  ({what})", flush=True)
        if args.markdown:
            print(f"| case | input | size | exit | seconds | peak RSS | output | promise (< {PROMISE_SECONDS:.0f} s, < 1 GiB, < 1 MB out) |")
            print("|---|---|---:|---:|---:|---:|---:|---|")
            for row in rows:
                print("| " + " | ".join(row) + " |")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
