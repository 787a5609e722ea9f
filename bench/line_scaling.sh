#!/usr/bin/env bash
# Issue 41 item 3: the strong-scaling table (bench/RESULTS.md, "Issue 41 item 3: strong scaling"). The example
# line (examples/line_hslm_check.json: 22 bridges, modal HSLM) and the seed throughput campaign
# (bench/seed_s3_throughput.json: 80 interaction passages) at 1 and 2 threads of one process, and 1 and 2 MPI
# ranks × 1 thread. Needs a build with -DVIADUCT_WITH_MPI=ON. Usage: bench/line_scaling.sh [BUILD_DIR] [WORK]
# Per run: the whole command's wall and CPU (user + sys of /usr/bin/time, the ranks included), the load
# average before it, and the busy share: CPU / (wall × threads) for threads, each rank's own CPU / the job's
# wall for ranks (each rank timed by its own /usr/bin/time), and the peak resident memory (per rank). Then every output compared with the 1-thread run:
# the line's line_summary.json, line.csv and every bridge's cases.csv; the campaign's cases.csv and
# summary.json without provenance.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
exe=$(realpath "$build/apps/viaduct")
work=${2:-$(mktemp -d /tmp/viaduct-bench-scaling.XXXXXX)}
mkdir -p "$work"
root_flag=""; [ "$(id -u)" = 0 ] && root_flag=--allow-run-as-root
echo "machine: $(lscpu | awk -F: '/Model name/ {gsub(/^ +/, "", $2); print $2}'), $(nproc) CPUs, shared; $(git rev-parse --short HEAD)"
printf '| campaign | run | load before | wall | CPU | busy share | peak RSS |\n|---|---|---|---|---|---|---|\n'
for c in line seed; do
  file=examples/line_hslm_check.json; [ "$c" = seed ] && file=bench/seed_s3_throughput.json
  for mode in t1 t2 np1 np2; do
    out="$work/$c-$mode"; rm -rf "$out" "$out".rank*
    load=$(cut -d' ' -f1 /proc/loadavg)
    case $mode in
      t1|t2) n=${mode#t}
        /usr/bin/time -f "%e %U %S %M" -o "$out.time" "$exe" run "$file" -o "$out" --threads "$n" --no-report >"$out.log" 2>&1 || true
        label="1 process × $n thread$([ "$n" = 1 ] || echo s)";;
      np1|np2) n=${mode#np}
        /usr/bin/time -f "%e %U %S %M" -o "$out.time" mpirun -np "$n" --bind-to none $root_flag \
          sh -c '/usr/bin/time -f "%e %U %S %M" -o "$0.rank$OMPI_COMM_WORLD_RANK" "$@"' "$out" "$exe" run "$file" -o "$out" \
          --threads 1 --no-report >"$out.log" 2>&1 || true
        label="mpirun -np $n × 1 thread";;
    esac
    # The last line: /usr/bin/time writes "Command exited with non-zero status 1" first for a failing line.
    read -r wall user sys rss < <(tail -n1 "$out.time")
    cpu=$(echo "$user + $sys" | bc)
    case $mode in
      t*) busy=$(echo "scale=2; $cpu / ($wall * $n)" | bc); mem="$((rss / 1024)) MB";;
      np*) busy=""; mem=""; for r in $(seq 0 $((n - 1))); do read -r rw ru rs rr < <(tail -n1 "$out.rank$r")
             busy="$busy${busy:+ · }rank $r $(echo "scale=2; ($ru + $rs) / $wall" | bc)"; mem="$mem${mem:+ · }$((rr / 1024)) MB"; done;;
    esac
    printf '| %s | %s | %s | %.1f s | %.1f s | %s | %s |\n' "$c" "$label" "$load" "$wall" "$cpu" "$busy" "$mem"
  done
  for mode in t2 np1 np2; do
    a="$work/$c-t1"; b="$work/$c-$mode"; same=yes
    if [ "$c" = line ]; then
      for f in line_summary.json line.csv; do cmp -s "$a/$f" "$b/$f" || same=no; done
      for d in "$a"/bridges/*/; do cmp -s "$d/cases.csv" "$b/bridges/$(basename "$d")/cases.csv" || same=no; done
    else
      cmp -s "$a/cases.csv" "$b/cases.csv" || same=no
      /usr/bin/python3 -c 'import json,sys
l=lambda d: {k: v for k, v in json.load(open(d + "/summary.json")).items() if k != "provenance"}
sys.exit(0 if l(sys.argv[1]) == l(sys.argv[2]) else 1)' "$a" "$b" || same=no
    fi
    echo "$c $mode: outputs byte-identical to the 1-thread run: $same"
  done
done
