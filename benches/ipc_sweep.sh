#!/bin/bash
# Times the planner library on IPC folders through `examples/ipc_run.rs` (release build):
#   cargo build --release --example ipc_run
#   benches/ipc_sweep.sh target/release/examples/ipc_run out.tsv gbfs hff 10 gripper blocks ...
# One line per problem: folder, problem, configuration, whole-process seconds, then ipc_run's
# output (outcome, cost, expanded, grounding seconds, search seconds, ground actions, facts).
bin=$1; out=$2; alg=$3; h=$4; secs=$5; shift 5
root=${IPC_ROOT:-../shared/benchmarks/ipc}
: > "$out"
for dn in "$@"; do
  d=$root/$dn
  ls "$d" | grep -v domain | grep pddl | sort | while read -r p; do
    s=$(date +%s.%N)
    r=$(timeout $((secs + 20)) "$bin" "$d/domain.pddl" "$d/$p" "$alg" "$h" "$secs" 2>/dev/null | head -1)
    e=$(date +%s.%N)
    echo -e "$dn\t$p\t$alg+$h\t$(echo "$e - $s" | bc)\t${r:-timeout}" >> "$out"
  done
done
