#!/usr/bin/env bash
# Runs the commands of docs/tutorial.md — its indented lines that start with "viaduct " — with the built
# program, in order, in an empty folder; each must exit as the tutorial says ("# exit N" after the
# command; 0 otherwise). So the tutorial cannot drift from what the program does.
# Usage: tutorial.sh VIADUCT_EXE TUTORIAL_MD WORK_DIR
set -uo pipefail
exe=$1 doc=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
n=0
while IFS= read -r line; do
  cmd=${line#    }
  expect=0
  if [[ $cmd =~ \#\ exit\ ([0-9]+) ]]; then expect=${BASH_REMATCH[1]}; fi
  cmd=${cmd%%#*}
  echo "tutorial \$ $cmd"
  eval "\"$exe\" ${cmd#viaduct }" > "step$n.log" 2>&1
  rc=$?
  cat "step$n.log"
  if [[ $rc != "$expect" ]]; then echo "tutorial: '$cmd' exited $rc, expected $expect"; exit 1; fi
  n=$((n + 1))
done < <(grep -E '^    viaduct ' "$doc")
[[ $n -ge 5 ]] || { echo "tutorial: only $n commands found in $doc"; exit 1; }
test -s bridge-results/report.html || { echo "tutorial: no report"; exit 1; }
echo "tutorial: $n commands ran as documented"
