#!/usr/bin/env bash
# Two builds of pressdem on one benchmark, run by run in alternation (A, B, B, A, A, B, ...), so that the
# machine's minute-to-minute changes of speed fall on both alike (docs/performance.md, "How to run them").
#
# usage: bench/alternate.sh ROUNDS BUILD_A BUILD_B BENCH [ARGS...]
#   ROUNDS   rounds of one A run and one B run
#   BUILD_A  build folder of the reference (for example a fresh build of the old commit:
#            git worktree add /tmp/old COMMIT && cmake -S /tmp/old -B /tmp/old/build -DCMAKE_BUILD_TYPE=Release
#            && make -C /tmp/old/build -j2 BENCH)
#   BUILD_B  build folder of the candidate (for example build)
#   BENCH    bed_throughput or press_throughput, then its arguments; give one repeat and one thread
#            count (the first JSON line of each run is taken)
# example: bench/alternate.sh 16 /tmp/old/build build bed_throughput 20 20 50 1 600 1
#
# Prints each round (ns per particle-step of A and B, and B / A), then the medians, the median of
# the rounds' ratios and in how many rounds B was faster.
set -euo pipefail
if [[ $# -lt 4 ]]; then
  sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
rounds=$1 a=$2 b=$3 bench=$4
shift 4
if ! [[ "$rounds" =~ ^[1-9][0-9]*$ ]]; then
  echo "alternate.sh: ROUNDS must be a positive whole number, got '$rounds'" >&2
  exit 2
fi
for build in "$a" "$b"; do
  if [[ ! -x "$build/bench/$bench" ]]; then
    echo "alternate.sh: no executable $build/bench/$bench (build it: make -C $build $bench)" >&2
    exit 2
  fi
done

# ns per particle-step of one run: 1e9 / particle_steps_per_s of its first JSON line.
ns_of_run() {
  local build=$1
  shift
  "$build/bench/$bench" "$@" 2>/dev/null | python3 -c '
import json, sys
first = next((line for line in sys.stdin if line.startswith("{")), None)
sys.stdin.read()  # the rest too: a benchmark writing to a closed pipe would die of SIGPIPE
if first is None:
    sys.exit("alternate.sh: the run printed no JSON line")
print("%.2f" % (1e9 / json.loads(first)["particle_steps_per_s"]))'
}

results=$(mktemp)
trap 'rm -f "$results"' EXIT
for ((r = 1; r <= rounds; ++r)); do
  # A then B in odd rounds, B then A in even ones: the second run of a pair is often a few per cent
  # slower on this host (identical builds gave B / A 1.02 to 1.05 in A-B order), which ABBA cancels.
  if ((r % 2)); then
    ta=$(ns_of_run "$a" "$@")
    tb=$(ns_of_run "$b" "$@")
  else
    tb=$(ns_of_run "$b" "$@")
    ta=$(ns_of_run "$a" "$@")
  fi
  echo "$ta $tb" >> "$results"
  awk -v r="$r" -v ta="$ta" -v tb="$tb" 'BEGIN { printf "round %d: A %.1f ns, B %.1f ns, B / A %.3f\n", r, ta, tb, tb / ta }'
done
python3 - "$results" <<'PY'
import statistics, sys
rows = [tuple(map(float, line.split())) for line in open(sys.argv[1])]
a = [r[0] for r in rows]
b = [r[1] for r in rows]
ratios = [y / x for x, y in rows]
print("medians: A %.1f ns, B %.1f ns per particle-step; median B / A %.3f; B faster in %d of %d rounds"
      % (statistics.median(a), statistics.median(b), statistics.median(ratios), sum(q < 1 for q in ratios), len(rows)))
PY
