#!/usr/bin/env bash
# pressdem against its peers in one run, one after the other on the same machine (docs/performance.md,
# "Against the peers"):
#   1. the dense bed: LAMMPS (../shared/peers/lammps_bed.in, 1 and 2 ranks) and
#      build/bench/bed_throughput 20 20 50 (1 and 2 threads), interleaved run by run;
#   2. the press head with 2 mm balls: LIGGGHTS (bench/peers/liggghts_press.in, 1 and 2 ranks), then
#      build/bench/press_throughput configs/press_2mm.yaml (1 and 2 threads), same dt and timed steps.
#
# usage: bench/peers/same_run.sh [REPEAT] [PRESS_REPEAT]
#   REPEAT        runs per rank/thread count for the bed and for pressdem's press (default 5)
#   PRESS_REPEAT  LIGGGHTS runs per rank count (default 1: each is a whole fill, about 4 minutes)
# environment: BUILD=build (pressdem build folder), SKIP_BED=1 or SKIP_PRESS=1 to leave a part out,
#   PRESS_STEPS=2000 (timed steps of both press runs), OUT=FILE (default build-peers/same_run.jsonl),
#   OMP_PROC_BIND=close and OMP_PLACES=cores for pressdem (its threads bound to cores, as mpirun binds
#   the peers' ranks), STATE_S=S to time both press codes from pressdem's consolidated state after S s
#   under the servo (run_liggghts_press.sh and press_throughput's 6th argument; the first run computes
#   and caches it, minutes)
#
# Writes every JSON line of every run to OUT, prints the medians side by side with the ratios.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
repeat="${1:-5}"
press_repeat="${2:-1}"
build="${BUILD:-$root/build}"
steps="${PRESS_STEPS:-2000}"
out="${OUT:-$root/build-peers/same_run.jsonl}"
python="${PYTHON:-/usr/bin/python3}"

die() { echo "same_run.sh: $*" >&2; exit 1; }
[[ "$repeat" =~ ^[1-9][0-9]*$ ]] || die "REPEAT must be a positive integer, got '$repeat'"
[[ "$press_repeat" =~ ^[1-9][0-9]*$ ]] || die "PRESS_REPEAT must be a positive integer, got '$press_repeat'"
for exe in bed_throughput press_throughput; do
  [[ -x "$build/bench/$exe" ]] || die "$build/bench/$exe not built (run ./run.sh or bash scripts/setup.sh first)"
done
# mpirun binds the peers' ranks to cores (--report-bindings shows it); pressdem's threads are bound
# the same way (OpenMP's standard variables; set them to override).
bind=(env OMP_PROC_BIND="${OMP_PROC_BIND:-close}" OMP_PLACES="${OMP_PLACES:-cores}")
mkdir -p "$(dirname "$out")"
: > "$out"
# How far apart the VM's two cores are: the time to hand one cache line between them (median of 3).
# The host may move the cores between runs; a far pair (150 ns and more, against under 80 for a
# near one) costs every code's second thread more (docs/performance.md, "How to run them").
handover() {
  if [[ -x "$build/bench/micro_benchmarks" ]]; then
    "$build/bench/micro_benchmarks" --benchmark_filter=cache_line_round_trip --benchmark_repetitions=3 \
      --benchmark_report_aggregates_only=true 2>/dev/null | awk '/_median/ {print $2 " " $3; exit}'
  else
    echo "not measured (no micro_benchmarks)"
  fi
}
echo "# same run on $(hostname), $(nproc) cores, $(date -u +%Y-%m-%dT%H:%M:%SZ); load: $(cut -d' ' -f1-3 /proc/loadavg); cache line between the cores: $(handover)" | tee -a "$out" >&2

if [[ -z "${SKIP_BED:-}" ]]; then
  # Interleaved, one run of each at a time, so that both codes see the same machine conditions.
  for ((i = 1; i <= repeat; i++)); do
    for n in 1 2; do
      echo "# bed round $i, $n: LAMMPS, then pressdem" >&2
      RANKS="$n" "$here/run_lammps_bed.sh" "" 1 2>/dev/null | grep -v '"summary"' | tee -a "$out" >&2
      "${bind[@]}" "$build/bench/bed_throughput" 20 20 50 1 2000 "$n" | grep '^{' | tee -a "$out" >&2
    done
  done
fi
if [[ -z "${SKIP_PRESS:-}" ]]; then
  echo "# press 2 mm: LIGGGHTS" >&2
  STATE_S="${STATE_S:-}" BUILD="$build" "$here/run_liggghts_press.sh" "$steps" "$press_repeat" | tee -a "$out" >&2
  echo "# press 2 mm: pressdem" >&2
  "${bind[@]}" "$build/bench/press_throughput" "$root/configs/press_2mm.yaml" 500 "$steps" "$repeat" 1,2 \
    ${STATE_S:+"$STATE_S"} | grep '^{' | tee -a "$out" >&2
fi
echo "# done $(date -u +%Y-%m-%dT%H:%M:%SZ); load: $(cut -d' ' -f1-3 /proc/loadavg); cache line between the cores: $(handover)" | tee -a "$out" >&2

"$python" - "$out" <<'EOF'
import json, statistics, sys
runs = [json.loads(l) for l in open(sys.argv[1]) if l.startswith("{") and '"summary"' not in l]
def rates(code, case, n, state="early"):
    """Particle-steps/s of every run of one code, case, state and thread/rank count, in run order."""
    key = "threads" if code == "pressdem" else "ranks"
    return [x["particle_steps_per_s"] for x in runs
            if x["code"] == code and x["case"] == case and x.get(key) == n and x.get("state", "early") == state]
def median(code, case, n, state="early"):
    r = rates(code, case, n, state)
    return (statistics.median(r), min(r), max(r), len(r)) if r else None
print("case        n   pressdem median (min..max, runs)        peer median (min..max, runs)            ratio")
for case, peer in (("bed", "lammps"), ("press_2mm", "liggghts")):
    for state in ("early", "consolidated"):
        for n in (1, 2):
            a, b = median("pressdem", case, n, state), median(peer, case, n, state)
            if not a or not b:
                continue
            label = case if state == "early" else case + " (consolidated)"
            print(f"{label:10s} {n:2d}   {a[0]:.3e} ({a[1]:.3e}..{a[2]:.3e}, {a[3]})   "
                  f"{peer} {b[0]:.3e} ({b[1]:.3e}..{b[2]:.3e}, {b[3]})   {a[0] / b[0]:.2f}x")
    if case == "bed":  # the rounds pair each LAMMPS run with the pressdem run right after it
        for n in (1, 2):
            ours, theirs = rates("pressdem", case, n), rates(peer, case, n)
            if ours and len(ours) == len(theirs):
                print(f"{case:10s} {n:2d}   round by round: " + ", ".join(f"{a / b:.2f}x" for a, b in zip(ours, theirs)))
    one, two = median("pressdem", case, 1), median("pressdem", case, 2)
    if one and two:
        print(f"{case:10s} pressdem speed-up 1 -> 2 threads: {two[0] / one[0]:.2f}x")
EOF
