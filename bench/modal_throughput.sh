#!/bin/sh
# Issue 41 item 2's modal figure: cases per minute end to end (parse, plan, the case loop with its store,
# the exports) and of the case loop alone (viaduct's own "cases/min this run") on a modal campaign —
# examples/uncertain_damping_study.json by default (70 620 modal cases: 321 bridges × 10 HSLM-A trains ×
# 22 speeds) — for two viaduct binaries run alternately, so that a shared machine's drift falls on both.
#   bench/modal_throughput.sh BEFORE/viaduct AFTER/viaduct [pairs] [threads] [campaign]
# Then checks that both gave byte-identical cases.csv, metrics.csv and summary.json (without provenance).
set -e
before=$1; after=$2; pairs=${3:-2}; threads=${4:-2}
here=$(cd "$(dirname "$0")" && pwd)
campaign=${5:-$here/../examples/uncertain_damping_study.json}
work=$(mktemp -d)
run() {  # run NAME BINARY
  rm -rf "$work/$1"
  /usr/bin/time -f "%e %U %S" -o "$work/time" "$2" run "$campaign" -o "$work/$1" --threads "$threads" --no-report \
    > "$work/out" 2>/dev/null || true
  n=$(sed -n 's/^viaduct run: .*: \([0-9]*\) cases, .*/\1/p' "$work/out" | head -1)
  loop=$(sed -n 's/.* cases, \([0-9.]*\) s on .*/\1/p' "$work/out" | head -1)
  read wall user sys <<EOT
$(tail -1 "$work/time")
EOT
  echo "$1 $wall $user $sys $n $loop" | awk '{printf "%-8s wall %6.2f s  cpu %6.2f s  %6d cases  %8.0f cases/min end to end  loop %6.2f s  %8.0f cases/min in the loop\n", $1, $2, $3+$4, $5, 60*$5/$2, $6, 60*$5/$6}'
}
for i in $(seq "$pairs"); do run before "$before"; run after "$after"; done
"$here/same_outputs.sh" "$work/before" "$work/after" && rm -rf "$work"
