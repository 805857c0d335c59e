#!/usr/bin/env bash
# Peer comparison: LIGGGHTS on the press scene with 2 mm balls (docs/peers.md).
#
# usage: bench/peers/run_liggghts_press.sh [NSTEPS] [REPEAT]
#   NSTEPS  timed steps with the worm turning (default 2000)
#   REPEAT  runs per rank count (default 1); every run does the whole pipeline
#           (insert, grow, settle, warm-up, timed)
# environment:
#   RANKS="1 2"        MPI rank counts
#   LIGGGHTS=liggghts  executable;  MPIRUN=mpirun;  PYTHON=python3
#   WORKDIR=DIR        meshes and run outputs (default: build-peers/liggghts_press in the repo,
#                      ignored by git); each run's screen output is kept there
#   NBALLS=50000 GROW=2000 SETTLE=5000 WARMUP=200 DT=1e-5 SKIN=0.0005   scene/phase settings
#   RES_DEG=3          angular resolution of the STL meshes (degrees)
#   STATE_S=S          instead of the fill: start from pressdem's state of SCENE after S seconds under
#                      the servo (the consolidated state that build/bench/press_throughput times with
#                      its 6th argument S), exported by BUILD/bench/export_liggghts_state;
#                      SCENE=configs/press_2mm.yaml, BUILD=build (NBALLS, GROW, SETTLE, WARMUP unused;
#                      the ball diameter and the case name are the scene's, DT and SKIN default to its)
#
# Prints one JSON line per run
#   {"code":"liggghts","case":"press_2mm","ranks":N,"atoms":A,"steps":S,"seconds":T,
#    "particle_steps_per_s":A*S/T, ...phase figures...}
# from the "Loop time of T on P procs for S steps with A atoms" line of the timed run, then one
# summary line per N (median/min/max).  Progress goes to stderr.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
nsteps="${1:-2000}"
repeat="${2:-1}"
ranks="${RANKS:-1 2}"
liggghts="${LIGGGHTS:-liggghts}"
mpirun="${MPIRUN:-mpirun}"
python="${PYTHON:-python3}"
work="${WORKDIR:-$root/build-peers/liggghts_press}"
nballs="${NBALLS:-50000}"
grow="${GROW:-2000}"
settle="${SETTLE:-5000}"
warmup="${WARMUP:-200}"
dt="${DT:-1e-5}"
skin="${SKIN:-0.0005}"
res_deg="${RES_DEG:-3}"
state_s="${STATE_S:-}"
scene="${SCENE:-$root/configs/press_2mm.yaml}"
build="${BUILD:-$root/build}"

die() { echo "run_liggghts_press.sh: $*" >&2; exit 1; }

command -v "$liggghts" >/dev/null 2>&1 ||
  die "LIGGGHTS executable '$liggghts' not found (Debian: apt-get install -y liggghts openmpi-bin; or set LIGGGHTS=)"
command -v "$mpirun" >/dev/null 2>&1 ||
  die "'$mpirun' not found (Debian: apt-get install -y openmpi-bin; or set MPIRUN=)"
command -v "$python" >/dev/null 2>&1 || die "'$python' not found (needed to write the STL meshes)"
for v in "$nsteps" "$repeat" "$nballs" "$grow" "$settle" "$warmup"; do
  [[ "$v" =~ ^[0-9]+$ ]] || die "step counts and REPEAT must be non-negative integers, got '$v'"
done
[[ "$repeat" -ge 1 && "$nsteps" -ge 1 && "$grow" -ge 1 ]] || die "NSTEPS, REPEAT and GROW must be >= 1"

mkdir -p "$work/meshes"
work="$(cd "$work" && pwd)"
version="$(cd "$work" && { echo | "$liggghts" -h 2>/dev/null || true; } | sed -n 's/^LIGGGHTS (Version \(.*\), compiled.*/\1/p' | head -1)"
echo "# liggghts: $(command -v "$liggghts") ($version); mpirun: $("$mpirun" --version 2>/dev/null | head -1)" >&2
echo "# nsteps $nsteps; repeat $repeat; ranks: $ranks; balls $nballs; grow $grow; settle $settle; warmup $warmup; dt $dt; host: $(hostname), $(nproc) cores" >&2

"$python" "$here/make_press_stl.py" --out "$work/meshes" --res-deg "$res_deg" > "$work/meshes/make_press_stl.log" ||
  die "make_press_stl.py failed"
if [[ -n "$state_s" ]]; then
  exporter="$build/bench/export_liggghts_state"
  [[ -x "$exporter" ]] || die "no $exporter (build it: cmake --build $build --target export_liggghts_state)"
  "$exporter" "$scene" "$state_s" "$work/state" >&2 || die "export_liggghts_state failed"
  state_var() { sed -n "s/^$1 //p" "$work/state/state.vars"; }
  worm_deg="$(state_var worm_deg)"
  cover_dz="$(state_var cover_dz)"
  diameter="$(state_var diameter)"
  case_name="$(state_var name)"
  dt="${DT:-$(state_var dt)}"
  skin="${SKIN:-$(state_var skin)}"
  echo "# from state: $scene after $state_s s (worm $worm_deg deg, cover dz $cover_dz m, d $diameter m, dt $dt s, skin $skin m)" >&2
fi
echo "# meshes: $work/meshes ($(sed -n 's/.*"triangles": \({[^}]*}\).*/\1/p' "$work/meshes/make_press_stl.log"))" >&2

results="$work/results.jsonl"
: > "$results"
for n in $ranks; do
  for ((i = 1; i <= repeat; i++)); do
    out="$work/liggghts_press_np${n}_run${i}.txt"
    echo "# np $n run $i ... (output: $out)" >&2
    if [[ -n "$state_s" ]]; then
      args=(-in "$here/liggghts_press_from_state.in" -var data "$work/state/state.data"
            -var worm_deg "$worm_deg" -var cover_dz "$cover_dz" -var d "$diameter")
    else
      args=(-in "$here/liggghts_press.in" -var nballs "$nballs" -var grow "$grow" -var settle "$settle"
            -var warmup "$warmup")
    fi
    if ! (cd "$work" && "$mpirun" --allow-run-as-root --oversubscribe -np "$n" \
            "$liggghts" "${args[@]}" -log none -var peerdir "$here" -var meshdir "$work/meshes" \
            -var nsteps "$nsteps" -var dt "$dt" -var skin "$skin" \
            > "$out" 2>&1); then
      grep -a 'ERROR' "$out" >&2 || tail -20 "$out" >&2
      die "LIGGGHTS failed (np $n run $i), see $out"
    fi
    grep -aq '^PRESS: done' "$out" || die "run did not finish (np $n run $i), see $out"
    # Loop time of T on P procs for S steps with A atoms, one per phase
    awk -v n="$n" -v want="$n" -v state="${state_s:+consolidated}" -v case_name="${case_name:-press_2mm}" '
      /^PRESS: phase / { ph = $3 }
      /^PRESS: inserted / { ins = $3 }
      /^PRESS: before timed:/ { vz0 = $5; z0 = $7 }
      /^PRESS: after timed:/ { vz1 = $5; z1 = $7; vmax = $11 }
      /^Loop time of / { T[ph] = $4; P[ph] = $6; S[ph] = $9; A[ph] = $12 }
      END {
        if (!("timed" in T)) { print "no timed Loop time line" > "/dev/stderr"; exit 1 }
        if (P["timed"] != want) { print "ran on " P["timed"] " procs, asked for " want > "/dev/stderr"; exit 1 }
        printf "{\"code\":\"liggghts\",\"case\":\"%s\",\"state\":\"%s\",\"ranks\":%d,\"atoms\":%d,\"steps\":%d,\"seconds\":%.6g,\"particle_steps_per_s\":%.6g",
               case_name, state == "" ? "early" : state, n, A["timed"], S["timed"], T["timed"], A["timed"] * S["timed"] / T["timed"]
        if (state != "") { printf "}\n"; exit 0 }
        printf ","
        printf "\"inserted\":%d,\"insert_seconds\":%.6g,\"grow_steps\":%d,\"grow_seconds\":%.6g,\"settle_steps\":%d,\"settle_seconds\":%.6g,",
               ins, T["insert"], S["grow"], T["grow"], S["settle"], T["settle"]
        printf "\"warmup_steps\":%d,\"warmup_seconds\":%.6g,\"vz_mean_before\":%.4g,\"vz_mean_after\":%.4g,\"z_mean_before\":%.8g,\"z_mean_after\":%.8g,\"vmax_after\":%.4g}\n",
               S["warmup"], T["warmup"], vz0, vz1, z0, z1, vmax
      }' "$out" | tee -a "$results"
  done
done

for n in $ranks; do
  grep "\"ranks\":$n," "$results" |
    sed 's/.*"atoms":\([0-9]*\),"steps":\([0-9]*\),"seconds":\([^,]*\),.*/\1 \2 \3/' |
    sort -g -k3 |
    awk -v n="$n" -v case_name="${case_name:-press_2mm}" '{ a = $1; s = $2; t[NR] = $3 }
      END {
        if (NR == 0) exit 1
        med = (NR % 2) ? t[(NR + 1) / 2] : (t[NR / 2] + t[NR / 2 + 1]) / 2
        printf "{\"code\":\"liggghts\",\"case\":\"%s\",\"ranks\":%d,\"summary\":true,\"runs\":%d,\"atoms\":%d,\"steps\":%d,", case_name, n, NR, a, s
        printf "\"seconds_median\":%.6g,\"seconds_min\":%.6g,\"seconds_max\":%.6g,", med, t[1], t[NR]
        printf "\"particle_steps_per_s_median\":%.6g,\"particle_steps_per_s_min\":%.6g,\"particle_steps_per_s_max\":%.6g}\n",
               a * s / med, a * s / t[NR], a * s / t[1] }'
done
