#!/usr/bin/env bash
# Peer throughput reference: LAMMPS on the 20x20x50 simple-cubic bed of 7 mm balls.
#
# usage: bench/peers/run_lammps_bed.sh [INPUT] [REPEAT]
#   INPUT   LAMMPS input (default: ../shared/peers/lammps_bed.in relative to the repo root)
#   REPEAT  runs per rank count (default 5)
# environment:
#   RANKS="1 2"   MPI rank counts to run
#   LMP=lmp       LAMMPS executable;  MPIRUN=mpirun
#   LOGDIR=DIR    keep each run's screen output there (default: a temporary folder, removed)
#
# For every run it prints one JSON line
#   {"code":"lammps","case":"bed","ranks":N,"atoms":A,"steps":S,"seconds":T,"particle_steps_per_s":A*S/T}
# taken from the "Loop time of T on P procs for S steps with A atoms" line of the second run
# (the timed run after the 200-step warm-up), then one summary line per N with the
# median/min/max of seconds and particle_steps_per_s.  Progress goes to stderr.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
input="${1:-$root/../shared/peers/lammps_bed.in}"
repeat="${2:-5}"
ranks="${RANKS:-1 2}"
lmp="${LMP:-lmp}"
mpirun="${MPIRUN:-mpirun}"

die() { echo "run_lammps_bed.sh: $*" >&2; exit 1; }

command -v "$lmp" >/dev/null 2>&1 ||
  die "LAMMPS executable '$lmp' not found (Debian: apt-get install -y lammps openmpi-bin; or set LMP=)"
command -v "$mpirun" >/dev/null 2>&1 ||
  die "'$mpirun' not found (Debian: apt-get install -y openmpi-bin; or set MPIRUN=)"
[[ -r "$input" ]] || die "input '$input' not readable"
[[ "$repeat" =~ ^[1-9][0-9]*$ ]] || die "REPEAT must be a positive integer, got '$repeat'"
input="$(cd "$(dirname "$input")" && pwd)/$(basename "$input")"

if [[ -n "${LOGDIR:-}" ]]; then
  mkdir -p "$LOGDIR"; work="$(cd "$LOGDIR" && pwd)"
else
  work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
fi

version="$(cd "$work" && { "$lmp" -h 2>/dev/null || true; } | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //p' | head -1)"
echo "# lammps: $(command -v "$lmp") ($version); mpirun: $("$mpirun" --version 2>/dev/null | head -1)" >&2
echo "# input: $input; repeat $repeat; ranks: $ranks; host: $(hostname), $(nproc) cores" >&2

results="$work/results.tsv"
: > "$results"
for n in $ranks; do
  for ((i = 1; i <= repeat; i++)); do
    out="$work/lammps_bed_np${n}_run${i}.txt"
    echo "# np $n run $i ..." >&2
    # run in the work folder so log.lammps and friends land there
    if ! (cd "$work" && "$mpirun" --allow-run-as-root --oversubscribe -np "$n" \
            "$lmp" -in "$input" -log none > "$out" 2>&1); then
      tail -20 "$out" >&2
      die "LAMMPS failed (np $n run $i), output above"
    fi
    line="$(grep '^Loop time of ' "$out" | sed -n 2p || true)"
    [[ -n "$line" ]] || { tail -20 "$out" >&2; die "no second 'Loop time' line in the output (np $n run $i)"; }
    # Loop time of T on P procs for S steps with A atoms
    read -r t p s a < <(echo "$line" | awk '{print $4, $6, $9, $12}')
    [[ "$p" == "$n" ]] || die "LAMMPS ran on $p procs, asked for $n"
    awk -v n="$n" -v a="$a" -v s="$s" -v t="$t" 'BEGIN {
      printf "{\"code\":\"lammps\",\"case\":\"bed\",\"ranks\":%d,\"atoms\":%d,\"steps\":%d,\"seconds\":%.6g,\"particle_steps_per_s\":%.6g}\n",
             n, a, s, t, a * s / t }' | tee -a "$results"
  done
done

# summary per rank count: median/min/max over the runs
for n in $ranks; do
  grep "\"ranks\":$n," "$results" |
    sed 's/.*"atoms":\([0-9]*\),"steps":\([0-9]*\),"seconds":\([^,]*\),.*/\1 \2 \3/' |
    sort -g -k3 |
    awk -v n="$n" '{ a = $1; s = $2; t[NR] = $3 }
      END {
        if (NR == 0) exit 1
        med = (NR % 2) ? t[(NR + 1) / 2] : (t[NR / 2] + t[NR / 2 + 1]) / 2
        printf "{\"code\":\"lammps\",\"case\":\"bed\",\"ranks\":%d,\"summary\":true,\"runs\":%d,\"atoms\":%d,\"steps\":%d,", n, NR, a, s
        printf "\"seconds_median\":%.6g,\"seconds_min\":%.6g,\"seconds_max\":%.6g,", med, t[1], t[NR]
        printf "\"particle_steps_per_s_median\":%.6g,\"particle_steps_per_s_min\":%.6g,\"particle_steps_per_s_max\":%.6g}\n",
               a * s / med, a * s / t[NR], a * s / t[1] }'
done
