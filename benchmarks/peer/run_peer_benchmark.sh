#!/usr/bin/env bash
# Peer benchmark: millfire against LAMMPS on the same machine (docs/peer-benchmark.md).
#
#   benchmarks/peer/run_peer_benchmark.sh [options]
#
# Both codes run the system of benchmarks/peer/{lammps_vial.in,millfire_vial.toml}: 6000
# grains, no ball, harmonic axial shaking, Hooke normal contacts, dt = 5e-6 s. Each run
# places a random gas, lets it fall into a bed at rest under millfire's settling drag
# (untimed, --settle-steps), then shakes for --steps steps (timed). Runs alternate between
# the codes over --rounds rounds; the table gives the best round of each configuration
# (particle-steps per second), the ratio of the bests and, since the host's speed drifts,
# the ratio round by round with its median. A neighbour-skin sweep (one run each) picks
# the skins first. Runs in about 14 minutes on 2 idle cores with the defaults; on a loaded
# machine the multi-threaded and multi-process figures collapse (the script warns when the
# load average is high).
#
# Options:
#   --rounds N           rounds of alternating runs (default 3)
#   --steps N            timed shaking steps per run (default 20000: 0.1 s of shaking; shorter
#                        windows are at the mercy of the hypervisor's noise)
#   --settle-steps N     untimed steps at rest before shaking, multiple of 200 (default 24000:
#                        0.12 s, the top grains reach the bed; 400 measures a dilute gas)
#   --particles N        grains (default 6000)
#   --json PATH          write the results there (default ./peer_benchmark.json)
#   --millfire PATH      millfire binary (default: $MILLFIRE, else build/core/millfire, else /tmp/build-peer/core/millfire,
#                        else millfire on the PATH)
#   --no-sweep           skip the neighbour-skin sweep; use --lammps-skin / --millfire-skin
#   --lammps-skin M      LAMMPS neighbor skin in m (default: the sweep's fastest, else 0.0003)
#   --millfire-skin MM   millfire neighbors.skin_mm (default: the sweep's fastest, else 0.1)
#   --skins "A B ..."    skins swept, in mm (default "0.2 0.3 0.4 0.5")
#   --no-mpi             skip LAMMPS on 2 MPI processes
#   --lab                also run LAMMPS in the lab frame (moving region) in every round
#                        (the sweep always runs it once per skin)
#   --workdir DIR        scratch directory (default: a fresh mktemp -d, removed at the end)
#   --keep               keep the scratch directory
#   --check              only check that millfire accepts the config of every skin's runs
#                        (millfire check; no run, no LAMMPS), and exit
# Installs nothing. Without lmp it says so, runs millfire alone and exits 0. A millfire run
# that fails is reported and left out, and the script exits 1 after writing the JSON.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
rounds=3 steps=20000 settle=24000 particles=6000 json="./peer_benchmark.json"
millfire="${MILLFIRE:-}" sweep=1 lammps_skin="" millfire_skin="" skins="0.2 0.3 0.4 0.5"
use_mpi=1 use_lab=0 workdir="" keep=0 check=0
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds) rounds="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --settle-steps) settle="$2"; shift 2 ;;
    --particles) particles="$2"; shift 2 ;;
    --json) json="$2"; shift 2 ;;
    --millfire) millfire="$2"; shift 2 ;;
    --no-sweep) sweep=0; shift ;;
    --lammps-skin) lammps_skin="$2"; shift 2 ;;
    --millfire-skin) millfire_skin="$2"; shift 2 ;;
    --skins) skins="$2"; shift 2 ;;
    --no-mpi) use_mpi=0; shift ;;
    --lab) use_lab=1; shift ;;
    --workdir) workdir="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    --check) check=1; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "run_peer_benchmark.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
if [ $((settle % 200)) -ne 0 ] || [ "$settle" -lt 400 ]; then
  echo "run_peer_benchmark.sh: --settle-steps must be a multiple of 200, at least 400 (millfire settles in blocks of 200)" >&2
  exit 2
fi
command -v python3 >/dev/null || { echo "run_peer_benchmark.sh: python3 is needed to parse the results" >&2; exit 2; }

if [ -z "$millfire" ]; then
  repo_build="$(cd "$(dirname "$0")/../.." && pwd)/build/core/millfire"  # scripts/run_tests.sh builds it
  if [ -x "$repo_build" ]; then millfire="$repo_build"
  elif [ -x /tmp/build-peer/core/millfire ]; then millfire=/tmp/build-peer/core/millfire
  elif command -v millfire >/dev/null; then millfire="$(command -v millfire)"
  fi
fi
if [ -z "$millfire" ] || [ ! -x "$millfire" ]; then
  echo "run_peer_benchmark.sh: no millfire binary; build one (cmake -S . -B /tmp/build-peer -G Ninja" \
       "-DMILLFIRE_ENABLE_RENDER=OFF -DMILLFIRE_ENABLE_TESTS=OFF -DMILLFIRE_ENABLE_BENCHMARKS=OFF &&" \
       "cmake --build /tmp/build-peer) or pass --millfire PATH" >&2
  exit 2
fi

have_lmp=1 have_mpi=0
if ! command -v lmp >/dev/null; then
  have_lmp=0
  echo "lammps not installed: apt-get install lammps"
  echo "note: LAMMPS is absent, so only millfire is measured and no ratio is given."
fi
if [ "$have_lmp" = 1 ] && [ "$use_mpi" = 1 ] && command -v mpirun >/dev/null; then have_mpi=1; fi

if [ -z "$workdir" ]; then workdir="$(mktemp -d -t peer-bench.XXXXXX)"; else mkdir -p "$workdir"; keep=1; fi
[ "$keep" = 1 ] || trap 'rm -rf "$workdir"' EXIT
results="$workdir/results.tsv"   # kind  code  variant  procs  threads  skin_mm  round  steps  particles  seconds
: > "$results"
dt=5e-6
until_s="$(python3 -c "print(repr($steps*$dt))")"
settle_s="$(python3 -c "print(repr($settle*$dt))")"

lammps_run() {  # kind round frame procs skin_m
  local kind="$1" round="$2" frame="$3" procs="$4" skin="$5"
  local log="$workdir/lmp-$kind-$round-$frame-np$procs-$skin.log"
  local cmd=(lmp -in "$here/lammps_vial.in" -var N "$particles" -var steps "$steps" -var settle "$settle"
             -var skin "$skin" -var frame "$frame" -log none -nocite -screen "$log")
  if [ "$procs" -gt 1 ]; then
    cmd=(mpirun -np "$procs" --allow-run-as-root --oversubscribe --mca mpi_yield_when_idle 1 "${cmd[@]}")
  fi
  if ! OMP_NUM_THREADS=1 "${cmd[@]}" >/dev/null 2>&1; then
    echo "  LAMMPS $frame np=$procs skin=$skin failed; see $log" >&2; tail -5 "$log" >&2 || true; return 0
  fi
  # "Loop time of X on P procs for S steps with N atoms": the last one is the shaking run.
  local line; line="$(grep '^Loop time of' "$log" | tail -1)"
  local secs s n; secs="$(awk '{print $4}' <<<"$line")"; s="$(awk '{print $9}' <<<"$line")"; n="$(awk '{print $12}' <<<"$line")"
  local skin_mm; skin_mm="$(python3 -c "print($skin*1e3)")"
  printf '%s\tLAMMPS\t%s\t%s\t1\t%s\t%s\t%s\t%s\t%s\n' "$kind" "gran/hooke, $frame frame" "$procs" "$skin_mm" "$round" "$s" "$n" "$secs" >> "$results"
  printf '  %-8s LAMMPS   %-5s np=%s skin=%s mm: %s s for %s steps -> %.3g particle-steps/s\n' "$kind" "$frame" "$procs" \
    "$skin_mm" "$secs" "$s" "$(python3 -c "print($n*$s/$secs)")"
}

# millfire's config for a skin (mm): the peer system's, with the count, the skin and a
# settling of exactly --settle-steps (its kinetic-energy criterion at the smallest value the
# key takes, which a bed under gravity does not reach in that time).
millfire_config() {
  sed -e "s/^count = .*/count = $particles/" -e "s/^skin_mm = .*/skin_mm = $1/" \
      -e "s/^max_time_s = .*/max_time_s = $settle_s/" -e "s/^kinetic_energy_per_body_J = .*/kinetic_energy_per_body_J = 1e-30/" \
      "$here/millfire_vial.toml"
}
millfire_failures=0

millfire_run() {  # kind round backend threads skin_mm [OMP_WAIT_POLICY]
  local kind="$1" round="$2" backend="$3" threads="$4" skin="$5" policy="${6:-}"
  local cfg="$workdir/millfire-$skin.toml" out="$workdir/mf-$kind-$round-$backend-t$threads-$skin${policy:+-$policy}"
  local variant="$backend${policy:+, OMP_WAIT_POLICY=$policy}"
  local env=(OMP_NUM_THREADS="$threads")
  # (millfire sets GOMP_SPINCOUNT=10000 unless set, which wins over the policy: a passive
  # run must say GOMP_SPINCOUNT=0 to sleep at once.)
  [ -n "$policy" ] && env+=(OMP_WAIT_POLICY="$policy" GOMP_SPINCOUNT=0)
  millfire_config "$skin" > "$cfg"
  rm -rf "$out"
  if ! env "${env[@]}" \
       "$millfire" --threads "$threads" --backend "$backend" run "$cfg" --out "$out" --until "$until_s" --quiet \
       > "$out.log" 2>&1; then
    echo "  millfire $backend t=$threads skin=$skin failed; see $out.log" >&2; tail -5 "$out.log" >&2 || true
    millfire_failures=$((millfire_failures + 1)); return 0
  fi
  python3 - "$out/summary.json" "$kind" "$round" "$variant" "$threads" "$skin" >> "$results" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
kind, rnd, variant, threads, skin = sys.argv[2:]
print("\t".join([kind, "millfire", variant, "1", str(d.get("threads", threads)), skin, rnd, str(d["steps"]),
                 str(d["particles"]), repr(d["wall_seconds"])]))
EOF
  tail -1 "$results" | awk -F'\t' -v k="$kind" '{printf "  %-8s millfire %s t=%s skin=%s mm: %s s for %s steps -> %.3g particle-steps/s\n", k, $3, $5, $6, $10, $8, $8*$9/$10}'
}

if [ "$check" = 1 ]; then
  for s in $skins ${millfire_skin:+$millfire_skin}; do
    millfire_config "$s" > "$workdir/check-$s.toml"
    "$millfire" check "$workdir/check-$s.toml" > /dev/null ||
      { echo "run_peer_benchmark.sh: millfire refuses the config of skin $s mm (above)" >&2; exit 1; }
  done
  echo "run_peer_benchmark.sh: millfire accepts the config of every skin ($skins${millfire_skin:+ $millfire_skin})"
  exit 0
fi

echo "peer benchmark: $particles grains, $settle settle steps (untimed), $steps timed shaking steps, $rounds rounds"
echo "  millfire: $millfire"
[ "$have_lmp" = 1 ] && echo "  LAMMPS:   $(command -v lmp) ($(lmp -h 2>/dev/null | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //p' | head -1))"
echo "  CPU:      $(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; load average $(cut -d' ' -f1-3 /proc/loadavg)"
load_before="$(cut -d' ' -f1-3 /proc/loadavg)"
load1="$(cut -d' ' -f1 /proc/loadavg)"
if python3 -c "import sys; sys.exit(0 if $load1 > $(nproc) - 0.5 else 1)"; then
  echo "  WARNING: load average $load1 on $(nproc) cores: other processes share the CPUs, so the 2-thread and"
  echo "           2-process figures below understate both codes (spinning OpenMP/MPI waits lose their time slices)."
fi

best_of() {  # kind code variant procs threads -> skin of the fastest (by mean particle-steps/s)
  python3 - "$results" "$@" <<'EOF'
import sys
path, kind, code, variant, procs, threads = sys.argv[1:]
best = None
for row in open(path):
    r = row.rstrip("\n").split("\t")
    if r[0] == kind and r[1] == code and r[2] == variant and r[3] == procs and r[4] == threads:
        rate = int(r[7]) * int(r[8]) / float(r[9])
        if best is None or rate > best[0]: best = (rate, r[5])
print(best[1] if best else "")
EOF
}

if [ "$sweep" = 1 ]; then
  echo "neighbour-skin sweep (1 run each; LAMMPS on 1 process, millfire openmp 2 threads):"
  for s in $skins; do
    m="$(python3 -c "print(repr($s*1e-3))")"
    if [ "$have_lmp" = 1 ]; then
      lammps_run sweep 0 vial 1 "$m"
      lammps_run sweep 0 lab 1 "$m"
    fi
    millfire_run sweep 0 openmp 2 "$s"
  done
  if [ -z "$lammps_skin" ] && [ "$have_lmp" = 1 ]; then
    ls_mm="$(best_of sweep LAMMPS "gran/hooke, vial frame" 1 1)"
    [ -n "$ls_mm" ] && lammps_skin="$(python3 -c "print(repr($ls_mm*1e-3))")"
    lab_mm="$(best_of sweep LAMMPS "gran/hooke, lab frame" 1 1)"
    [ -n "$lab_mm" ] && lammps_lab_skin="$(python3 -c "print(repr($lab_mm*1e-3))")"
  fi
  [ -z "$millfire_skin" ] && millfire_skin="$(best_of sweep millfire "openmp" 1 2)"
fi
lammps_skin="${lammps_skin:-0.0003}"
lammps_lab_skin="${lammps_lab_skin:-$lammps_skin}"
millfire_skin="${millfire_skin:-0.1}"
echo "rounds: LAMMPS skin $lammps_skin m (vial frame), $lammps_lab_skin m (lab frame); millfire skin_mm $millfire_skin"

for r in $(seq 1 "$rounds"); do
  echo "round $r of $rounds:"
  if [ "$have_lmp" = 1 ]; then
    lammps_run round "$r" vial 1 "$lammps_skin"
    [ "$have_mpi" = 1 ] && lammps_run round "$r" vial 2 "$lammps_skin"
  fi
  millfire_run round "$r" openmp 2 "$millfire_skin"
  millfire_run round "$r" openmp 2 "$millfire_skin" passive
  if [ "$have_lmp" = 1 ] && [ "$use_lab" = 1 ]; then
    lammps_run round "$r" lab 1 "$lammps_lab_skin"
    [ "$have_mpi" = 1 ] && lammps_run round "$r" lab 2 "$lammps_lab_skin"
  fi
  millfire_run round "$r" openmp 1 "$millfire_skin"
  millfire_run round "$r" serial 1 "$millfire_skin"
done
load_after="$(cut -d' ' -f1-3 /proc/loadavg)"

commit="$(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo unknown)"
# "-dirty": the source millfire is built from (not the docs) has uncommitted changes.
dirty="$(git -C "$here/../.." status --porcelain -uno -- CMakeLists.txt core kernels render benchmarks 2>/dev/null | grep -q . && echo "-dirty" || true)"
cpu="$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -1)"
lmp_version="$([ "$have_lmp" = 1 ] && lmp -h 2>/dev/null | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //p' | head -1 || true)"
python3 - "$results" "$json" <<EOF
import json, sys, collections, statistics
path, out = sys.argv[1:]
rows = [r.rstrip("\n").split("\t") for r in open(path) if r.strip()]
def rate(r): return int(r[7]) * int(r[8]) / float(r[9])
groups = collections.OrderedDict()
for r in rows:
    if r[0] != "round": continue
    groups.setdefault((r[1], r[2], int(r[3]), int(r[4]), r[5]), []).append(rate(r))
table = []
for (code, variant, procs, threads, skin), rates in groups.items():
    table.append({"code": code, "variant": variant, "processes": procs, "threads": threads, "skin_mm": float(skin),
                  "particle_steps_per_s_best": max(rates), "particle_steps_per_s_rounds": rates})
lammps = [t for t in table if t["code"] == "LAMMPS"]
lbest = max(lammps, key=lambda t: t["particle_steps_per_s_best"]) if lammps else None
mf2 = [t for t in table if t["code"] == "millfire" and t["variant"].startswith("openmp") and t["threads"] == 2]
mbest = max(mf2, key=lambda t: t["particle_steps_per_s_best"]) if mf2 else None
ratio = mbest["particle_steps_per_s_best"] / lbest["particle_steps_per_s_best"] if (lbest and mbest) else None
ratios = {t["variant"]: t["particle_steps_per_s_best"] / lbest["particle_steps_per_s_best"] for t in mf2} if lbest else {}
# Round by round: the host's speed drifts over minutes, and a round's runs follow each other,
# so each round's ratio compares the codes under nearly the same conditions.
round_ratios = []
if lbest and mbest:
    for rnd in sorted({r[6] for r in rows if r[0] == "round"}, key=int):
        same = [r for r in rows if r[0] == "round" and r[6] == rnd]
        l = [rate(r) for r in same if r[1] == "LAMMPS"]
        m = [rate(r) for r in same if r[1] == "millfire" and r[2] == mbest["variant"] and int(r[4]) == 2]
        if l and m: round_ratios.append(max(m) / max(l))
round_median = statistics.median(round_ratios) if round_ratios else None
sweep = [{"code": r[1], "variant": r[2], "processes": int(r[3]), "threads": int(r[4]), "skin_mm": float(r[5]),
          "particle_steps_per_s": rate(r)} for r in rows if r[0] == "sweep"]
print()
print("%-9s %-33s %5s %7s %7s %18s" % ("code", "variant", "procs", "threads", "skin_mm", "particle-steps/s"))
for t in table:
    print("%-9s %-33s %5d %7d %7g %18.4g%s" % (t["code"], t["variant"], t["processes"], t["threads"], t["skin_mm"],
          t["particle_steps_per_s_best"], "   <- LAMMPS best" if t is lbest else ("   <- millfire 2-thread best" if t is mbest else "")))
print("(best of %d rounds; each run: %d timed steps after %d settle steps, %d grains)" % (${rounds}, ${steps}, ${settle}, ${particles}))
if ratio is not None:
    for v, x in ratios.items(): print("millfire %s, 2 threads / LAMMPS best = %.3f" % (v, x))
    print("millfire openmp 2 threads (best policy) / LAMMPS best = %.3f   (project target: >= 3)" % ratio)
    if round_ratios:
        print("round by round (millfire %s 2 threads / that round's LAMMPS best): %s; median %.3f"
              % (mbest["variant"], ", ".join("%.2f" % x for x in round_ratios), round_median))
else:
    print("no ratio: LAMMPS was not measured" if not lbest else "no ratio: millfire openmp 2 threads was not measured")
doc = {"date": "$(date -u +%Y-%m-%d)",
       "system": {"particles": ${particles}, "diameter_m": 6e-4, "mass_kg": 7e-7, "vial_length_m": 0.058,
                  "vial_diameter_m": 0.038, "motion": "harmonic x = a sin(w t), a = 0.025 m, f = 14.58 Hz",
                  "time_step_s": 5e-6, "settle_steps": ${settle}, "timed_steps": ${steps}, "rounds": ${rounds},
                  "start": "random gas in the vial, settled at rest for settle_steps (untimed), then shaken"},
       "machine": {"cpu": "${cpu}", "cores": $(nproc), "load_average_before": "${load_before}",
                   "load_average_after": "${load_after}"},
       "millfire": {"binary": "${millfire}", "binary_built": "$(date -r "$millfire" '+%Y-%m-%d %H:%M:%S %z')",
                    "repo_head_now": "${commit}${dirty}",
                    "note": "repo_head_now is the checkout's HEAD when the benchmark ran, not necessarily the binary's source"},
       "lammps": {"version": "${lmp_version}", "mpirun": bool(${have_mpi})},
       "table": table, "lammps_best": lbest, "millfire_openmp2_best": mbest,
       "ratio_millfire_openmp2_over_lammps_best": ratio, "ratios_by_millfire_variant": ratios,
       "ratios_by_round": round_ratios, "ratio_median_of_rounds": round_median,
       "skin_sweep": sweep}
with open(out, "w") as f: json.dump(doc, f, indent=2)
print("wrote", out)
EOF
if [ "$millfire_failures" -gt 0 ]; then
  echo "run_peer_benchmark.sh: $millfire_failures millfire run(s) failed (above); the table lacks them" >&2
  exit 1
fi
