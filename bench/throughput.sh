#!/bin/sh
# Issue 41's throughput figure: interaction passages per core-second end to end (parse, the case loop, the
# post-run reruns, the exports) on bench/seed_s3_throughput.json (80 passages of the seed's §3 model), for
# two viaduct binaries run alternately, so that a shared machine's drift falls on both alike.
#   bench/throughput.sh BEFORE/viaduct AFTER/viaduct [pairs] [threads]
# Prints per run: wall s, user+sys CPU s, passages per core-second (80 / (wall × threads)) and per CPU
# second (80 / CPU), then checks that both gave byte-identical cases.csv, metrics.csv and summary.json
# (without provenance). Instruction counts (repeatable on a shared machine): run one binary under
# `valgrind --tool=callgrind` on a reduced copy (fewer speeds and realisations), as bench/RESULTS.md says.
set -e
before=$1; after=$2; pairs=${3:-2}; threads=${4:-2}
here=$(cd "$(dirname "$0")" && pwd)
campaign=$here/seed_s3_throughput.json
work=$(mktemp -d)
run() {  # run NAME BINARY
  rm -rf "$work/$1"
  /usr/bin/time -f "%e %U %S" -o "$work/time" "$2" run "$campaign" -o "$work/$1" --threads "$threads" --no-report -q || true
  read wall user sys < "$work/time"
  echo "$1 $wall $user $sys" | awk -v t="$threads" '{cpu=$3+$4; printf "%-8s wall %6.2f s  cpu %6.2f s  %5.2f passages/core-s  %5.2f passages/cpu-s\n", $1, $2, cpu, 80/($2*t), 80/cpu}'
}
i=1
while [ $i -le "$pairs" ]; do
  run before "$before"
  run after "$after"
  i=$((i + 1))
done
"$here/same_outputs.sh" "$work/before" "$work/after"
rm -rf "$work"
