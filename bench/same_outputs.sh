#!/bin/sh
# Whether two runs' folders hold byte-identical cases.csv and metrics.csv and the same summary.json
# (without provenance): the check bench/throughput.sh and bench/modal_throughput.sh end with.
#   bench/same_outputs.sh DIR_A DIR_B
for f in cases.csv metrics.csv; do cmp "$1/$f" "$2/$f" && echo "$f identical"; done
/usr/bin/python3 - "$1" "$2" <<'PY'
import json, sys
def load(d):
    s = json.load(open(d + "/summary.json")); s.pop("provenance", None); return s
print("summary.json identical (without provenance)" if load(sys.argv[1]) == load(sys.argv[2]) else "summary.json DIFFERS")
PY
