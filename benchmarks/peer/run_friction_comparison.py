#!/usr/bin/env python3
"""Friction side by side: millfire against LAMMPS on the shaken vial (docs/peer-benchmark.md).

    benchmarks/peer/run_friction_comparison.py [--models hooke,hertz,hertz_tsuji] [--seeds 1,2,3]
        [--steps 40000] [--settle 24000] [--particles 6000] [--mu 0.5] [--threads 2]
        [--lammps-procs 1,2] [--millfire-skin 0.4] [--lammps-skin 0.4] [--millfire PATH]
        [--workdir DIR] [--json PATH]

Both codes run the grains of benchmarks/peer/millfire_vial.toml (6000 grains of 0.6 mm, no
ball, harmonic axial shaking at 14.58 Hz and 25 mm, dt = 5 us) with friction mu on every
contact and history, in the vial frame, for each model:
  hooke  millfire's linear law in its raw form with Cundall-Strack springs (k_t = 2/7 k_n,
         g_t = g_n / 2) against LAMMPS gran/hooke/history + wall/gran/region hooke/history
         with the same numbers (kt = 2/7 kn, gammat = gamman / 2): the same model;
  hertz  millfire's Hertz-Mindlin law for 5 MPa grains (nu = 0.3) in a steel vial, e = 0.5,
         against LAMMPS gran/hertz/history + wall/gran/region hertz/history with the same
         elastic constants (kn = 4/3 E*, kt = 8 G*); LAMMPS' dashpot grows as sqrt(R* d)
         where millfire's grows as (R* d)^(1/4), so gamman is set for each pair type to
         restitute 0.5 at a 1 m/s impact (and gammat = gamman / 2), the closest match;
  hertz_tsuji  the same millfire runs against LAMMPS pair granular + wall/gran/region
         granular (hertz, tangential mindlin, damping tsuji), whose dashpot
         alpha sqrt(m* (4/3) E* sqrt(R* d)) has millfire's form: alpha = sqrt(5) beta(e)
         is millfire's coefficient (the restitution handed to tsuji is the one its
         polynomial turns into that alpha, 0.367 for e = 0.5) and eta_t / eta_n =
         sqrt(4 G* / E*) millfire's ratio: the same model (neither clamps the normal force
         at zero, as in every model here: millfire_vial.toml's clamp_attraction = false).
Each run settles the random gas at rest (untimed, --settle steps with a drag of 20/s), then
shakes for --steps steps, writing the grains' positions and velocities every 250 steps. The
tables compare, per model, over the seeds:
  - the mean kinetic energy per grain over the second half of the shaking (translational,
    vial frame), each code's mean and its run-to-run spread (max - min over the seeds);
  - the powder's distribution along the axis in 8 phase bins of the cycle (2 mm bins, the
    second half of the shaking): the L1 distance between the two codes' seed-averaged
    histograms beside the largest L1 distance between two seeds of one code;
  - the speed: particle-steps per second of the shaking, LAMMPS' "Loop time" against
    millfire's stepping time (its output time taken out). Each seed is a round: LAMMPS on
    each of --lammps-procs process counts, then millfire, one after the other, so that a
    round's runs meet nearly the same machine; the ratio is taken against LAMMPS' best
    count, for the bests over the rounds and round by round (with its median). The
    kinetic energies and histograms of LAMMPS are those of its first process count.
Both take a neighbour skin of 0.4 mm by default (millfire with friction runs faster at 0.4 mm
than at 0.5, its fastest without; --millfire-skin, --lammps-skin). Needs lmp (Debian's lammps package) and a
millfire binary; installs nothing.
"""
import argparse
import glob
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
from provenance import provenance  # noqa: E402  (benchmarks/provenance.py)
DT = 5e-6
MASS, DIAMETER = 7e-7, 6e-4
FREQUENCY = 14.58
HALF_LENGTH = 0.029
# millfire's (e, t_c) = (0.5, 50 us) defaults as raw constants (see millfire_vial.toml).
KN_PP, KN_PW, GAMMA_N = 1449.008, 2898.016, 27725.887
SOFT_E, SOFT_NU = 5e6, 0.3       # the grains of the hertz model
STEEL_E, STEEL_NU = 200e9, 0.30  # the vial
DUMP_EVERY = 250
PHASES = 8
BIN = 2e-3


def effective_moduli(e1, nu1, e2, nu2):
    e_star = 1 / ((1 - nu1 ** 2) / e1 + (1 - nu2 ** 2) / e2)
    g1, g2 = e1 / (2 * (1 + nu1)), e2 / (2 * (1 + nu2))
    g_star = 1 / ((2 - nu1) / g1 + (2 - nu2) / g2)
    return e_star, g_star


def lammps_hertz_restitution(kn, gamma_n, r_eff, m_eff, speed=1.0):
    """e of m x'' = -sqrt(R x) (kn x + m gamma_n x') (LAMMPS' gran/hertz), RK4."""
    x, v = 0.0, speed
    t_scale = (m_eff / (kn * math.sqrt(r_eff))) ** 0.4 * speed ** -0.2
    h = t_scale / 4000
    def acc(x, v):
        s = math.sqrt(r_eff * max(x, 0.0))
        return -s * (kn * x + m_eff * gamma_n * v) / m_eff
    for _ in range(200000):
        k1x, k1v = v, acc(x, v)
        k2x, k2v = v + 0.5 * h * k1v, acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v)
        k3x, k3v = v + 0.5 * h * k2v, acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v)
        k4x, k4v = v + h * k3v, acc(x + h * k3x, v + h * k3v)
        x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        if x < 0:
            return -v / speed
    raise RuntimeError("the impact did not end")


def gamma_for_restitution(kn, r_eff, m_eff, e=0.5):
    lo, hi = 0.0, 1.0
    while lammps_hertz_restitution(kn, hi, r_eff, m_eff) > e:
        hi *= 4
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if lammps_hertz_restitution(kn, mid, r_eff, m_eff) > e:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def tsuji_alpha(cor):
    """LAMMPS pair granular's damping tsuji: alpha(e), eta_n = alpha sqrt(m* k_n a)."""
    return (1.2728 - 4.2783 * cor + 11.087 * cor ** 2 - 22.348 * cor ** 3 + 27.467 * cor ** 4
            - 18.022 * cor ** 5 + 4.8218 * cor ** 6)


def tsuji_cor_for(alpha):
    """The restitution to give LAMMPS' tsuji damping for the coefficient alpha (alpha falls with e)."""
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if tsuji_alpha(mid) > alpha:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def millfire_tsuji_alpha(e):
    """millfire's Hertz dashpot 2 sqrt(5/6) beta sqrt(2 E* a m*) as LAMMPS' alpha sqrt(m* (4/3) E* a)."""
    beta = -math.log(e) / math.sqrt(math.pi ** 2 + math.log(e) ** 2)
    return math.sqrt(5) * beta


def constants(model, mu):
    if model == "hooke":
        lammps = dict(kn_pp=KN_PP, kt_pp=2 / 7 * KN_PP, kn_pw=KN_PW, kt_pw=2 / 7 * KN_PW, gamman=GAMMA_N,
                      gammat=GAMMA_N / 2, gamman_pw=GAMMA_N, gammat_pw=GAMMA_N / 2)
        sets = [f"contact.particle_particle={{ stiffness_N_per_m = {KN_PP}, damping_kg_per_s = 9.704060e-3, "
                f"friction = {mu} }}",
                f"contact.particle_vial={{ stiffness_N_per_m = {KN_PW}, damping_kg_per_s = 1.940812e-2, "
                f"friction = {mu} }}"]
        return lammps, sets
    a = DIAMETER / 2
    e_pp, g_pp = effective_moduli(SOFT_E, SOFT_NU, SOFT_E, SOFT_NU)
    e_pw, g_pw = effective_moduli(SOFT_E, SOFT_NU, STEEL_E, STEEL_NU)
    gn_pp = gamma_for_restitution(4 / 3 * e_pp, a / 2, MASS / 2)
    gn_pw = gamma_for_restitution(4 / 3 * e_pw, a, MASS)
    lammps = dict(kn_pp=4 / 3 * e_pp, kt_pp=8 * g_pp, kn_pw=4 / 3 * e_pw, kt_pw=8 * g_pw, gamman=gn_pp,
                  gammat=gn_pp / 2, gamman_pw=gn_pw, gammat_pw=gn_pw / 2)
    if model == "hertz_tsuji":  # millfire's dashpot: the same form, its coefficient and tangential ratio
        lammps.update(cor=tsuji_cor_for(millfire_tsuji_alpha(0.5)), xt_pp=math.sqrt(4 * g_pp / e_pp),
                      xt_pw=math.sqrt(4 * g_pw / e_pw))
    sets = [f"materials.soft={{ youngs_modulus_GPa = {SOFT_E / 1e9}, poisson_ratio = {SOFT_NU} }}",
            "powder.material=soft", "vial.material=steel",
            f"contact.particle_particle={{ model = \"hertz\", restitution = 0.5, friction = {mu} }}",
            f"contact.particle_vial={{ model = \"hertz\", restitution = 0.5, friction = {mu} }}"]
    return lammps, sets


def observables(frames, t_from):
    """frames: [(t, xs, speeds_sq)] -> (mean KE per grain, {phase: histogram})."""
    bins = int(round(2 * HALF_LENGTH / BIN))
    period = 1 / FREQUENCY
    ke, counted = 0.0, 0
    hist = [[0.0] * bins for _ in range(PHASES)]
    samples = [0] * PHASES
    for t, xs, v2 in frames:
        if t < t_from - 1e-12:
            continue
        ke += 0.5 * MASS * sum(v2) / len(v2)
        counted += 1
        p = int(((t / period) % 1.0) * PHASES) % PHASES
        samples[p] += 1
        for x in xs:
            k = min(bins - 1, max(0, int((x + HALF_LENGTH) / BIN)))
            hist[p][k] += 1.0 / len(xs)
    for p in range(PHASES):
        if samples[p]:
            hist[p] = [h / samples[p] for h in hist[p]]
    return ke / max(counted, 1), hist


def l1(a, b):
    return sum(abs(x - y) for pa, pb in zip(a, b) for x, y in zip(pa, pb)) / len(a)


def read_lammps_dump(path):
    frames = []
    with open(path) as f:
        while True:
            line = f.readline()
            if not line:
                break
            if line.startswith("ITEM: TIMESTEP"):
                step = int(f.readline())
                f.readline()
                n = int(f.readline())
                for _ in range(4):
                    f.readline()
                f.readline()  # ITEM: ATOMS x vx vy vz
                xs, v2 = [], []
                for _ in range(n):
                    x, vx, vy, vz = map(float, f.readline().split())
                    xs.append(x)
                    v2.append(vx * vx + vy * vy + vz * vz)
                frames.append((step * DT, xs, v2))
    return frames


def read_millfire_snapshots(run_dir):
    frames = []
    for path in sorted(glob.glob(os.path.join(run_dir, "snapshots", "snapshot_*.vtp"))):
        text = open(path).read()
        t = float(re.search(r'Name="TIME"[^>]*>([^<]+)<', text).group(1))
        points = re.search(r"<Points>\s*<DataArray[^>]*>([^<]*)<", text).group(1).split()
        velocity = re.search(r'Name="velocity"[^>]*>([^<]*)<', text).group(1).split()
        xs = [float(points[3 * i]) for i in range(len(points) // 3)]
        v = list(map(float, velocity))
        v2 = [v[3 * i] ** 2 + v[3 * i + 1] ** 2 + v[3 * i + 2] ** 2 for i in range(len(v) // 3)]
        frames.append((t, xs, v2))
    return frames


def run_lammps(model, seed, procs, args, lammps, workdir):
    dump = os.path.join(workdir, f"lmp-{model}-{seed}.dump")
    log = os.path.join(workdir, f"lmp-{model}-{seed}.log")
    cmd = ["lmp", "-in", os.path.join(HERE, "lammps_vial_friction.in"), "-log", "none", "-nocite", "-screen", log,
           "-var", "N", str(args.particles), "-var", "steps", str(args.steps), "-var", "settle", str(args.settle),
           "-var", "seed", str(12344 + seed), "-var", "model", model, "-var", "mu", str(args.mu),
           "-var", "skin", repr(args.lammps_skin * 1e-3),
           "-var", "dump", str(DUMP_EVERY), "-var", "dumpfile", dump]
    for k, v in lammps.items():
        cmd += ["-var", k, repr(v)]
    if procs > 1:
        cmd = ["mpirun", "-np", str(procs), "--allow-run-as-root", "--oversubscribe"] + cmd
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, env=dict(os.environ, OMP_NUM_THREADS="1"))
    loop = [l for l in open(log) if l.startswith("Loop time of")][-1].split()
    seconds, steps, atoms = float(loop[3]), int(loop[8]), int(loop[11])
    frames = read_lammps_dump(dump)
    os.remove(dump)
    return frames, atoms * steps / seconds


def millfire_sets(seed, args, sets):
    """The --set arguments of a millfire run of the comparison."""
    out = []
    for s in [f"run.seed={seed}", f"powder.count={args.particles}", f"settling.max_time_s={args.settle * DT}",
              f"neighbors.skin_mm={args.millfire_skin}", f"output.snapshot_interval_ms={DUMP_EVERY * DT * 1e3}",
              "output.checkpoint_interval_s=0"] + list(sets):
        out += ["--set", s]
    return out


def run_millfire(model, seed, args, sets, workdir):
    out = os.path.join(workdir, f"mf-{model}-{seed}")
    until = args.steps * DT
    cmd = [args.millfire, "run", os.path.join(HERE, "millfire_vial.toml"), "--quiet", "--until", repr(until),
           "--out", out] + millfire_sets(seed, args, sets) + ["--threads", str(args.threads)]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    summary = json.load(open(os.path.join(out, "summary.json")))
    stages = summary.get("stage_seconds", {})
    stepping = summary["wall_seconds"] - stages.get("measurement", 0.0) - stages.get("render", 0.0)
    frames = read_millfire_snapshots(out)
    shutil.rmtree(out)
    return frames, args.particles * summary["steps"] / stepping


def provenance_with_lammps():
    """The benchmarks' provenance (benchmarks/provenance.py) and LAMMPS' version."""
    version = ""
    try:
        help_text = subprocess.run(["lmp", "-h"], capture_output=True, text=True).stdout
        version = next((line.split(" - ", 1)[1].strip() for line in help_text.splitlines()
                        if line.startswith("Large-scale Atomic/Molecular Massively Parallel Simulator - ")), "")
    except OSError:
        pass
    return dict(provenance(), lammps_version=version or "unknown")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--models", default="hooke,hertz,hertz_tsuji")
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--steps", type=int, default=40000)
    ap.add_argument("--settle", type=int, default=24000)
    ap.add_argument("--particles", type=int, default=6000)
    ap.add_argument("--mu", type=float, default=0.5)
    ap.add_argument("--threads", type=int, default=2, help="millfire's OpenMP threads")
    ap.add_argument("--lammps-procs", default="1,2",
                    help="LAMMPS' MPI process counts, comma-separated (mpirun above 1); its best is compared")
    ap.add_argument("--millfire-skin", type=float, default=0.4, help="millfire's neighbors.skin_mm")
    ap.add_argument("--lammps-skin", type=float, default=0.4, help="LAMMPS' neighbor skin, mm")
    ap.add_argument("--millfire", default=os.environ.get("MILLFIRE", os.path.join(HERE, "../../build/core/millfire")))
    ap.add_argument("--workdir")
    ap.add_argument("--json", default="friction_comparison.json")
    ap.add_argument("--check", action="store_true",
                    help="only check that millfire accepts every model's config (millfire check; no LAMMPS), and exit")
    args = ap.parse_args()
    started = provenance_with_lammps()  # the source as the runs find it
    if args.check:
        for model in args.models.split(","):
            _, sets = constants(model, args.mu)
            cmd = [args.millfire] + millfire_sets(1, args, sets) + ["check", os.path.join(HERE, "millfire_vial.toml")]
            if subprocess.run(cmd, stdout=subprocess.DEVNULL).returncode != 0:
                print(f"run_friction_comparison.py: millfire refuses the {model} model's config (above)",
                      file=sys.stderr)
                return 1
        print(f"run_friction_comparison.py: millfire accepts the config of every model ({args.models})")
        return 0
    if not shutil.which("lmp"):
        print("run_friction_comparison.py: lmp not found (Debian: apt-get install lammps)", file=sys.stderr)
        return 2
    if not os.access(args.millfire, os.X_OK):
        print(f"run_friction_comparison.py: no millfire binary at {args.millfire}; pass --millfire", file=sys.stderr)
        return 2
    workdir = args.workdir or tempfile.mkdtemp(prefix="friction-peer.")
    os.makedirs(workdir, exist_ok=True)
    seeds = [int(s) for s in args.seeds.split(",")]
    process_counts = [int(p) for p in str(args.lammps_procs).split(",")]
    t_from = args.steps * DT / 2
    results = {}
    for model in args.models.split(","):
        lammps, sets = constants(model, args.mu)
        per_code = {"LAMMPS": [], "millfire": []}
        rounds = []
        for seed in seeds:  # a round: LAMMPS at each process count, then millfire
            lammps_speeds = {}
            for procs in process_counts:
                frames, speed = run_lammps(model, seed, procs, args, lammps, workdir)
                lammps_speeds[procs] = speed
                print(f"{model:6} LAMMPS    seed {seed}, {procs} process(es): {speed:.4g} particle-steps/s", flush=True)
                if procs == process_counts[0]:
                    ke, hist = observables(frames, t_from)
                    first = dict(seed=seed, ke=ke, hist=hist)
            best = max(lammps_speeds.values())
            per_code["LAMMPS"].append(dict(first, speed=best, speed_by_procs=lammps_speeds))
            frames, speed = run_millfire(model, seed, args, sets, workdir)
            ke, hist = observables(frames, t_from)
            per_code["millfire"].append(dict(seed=seed, ke=ke, hist=hist, speed=speed))
            rounds.append(speed / best)
            print(f"{model:6} LAMMPS    seed {seed}: KE/grain {first['ke']:.4e} J")
            print(f"{model:6} millfire  seed {seed}: KE/grain {ke:.4e} J, {speed:.4g} particle-steps/s; "
                  f"round ratio {speed / best:.2f}", flush=True)
        summary = {}
        for code, runs in per_code.items():
            kes = [r["ke"] for r in runs]
            mean_hist = [[sum(r["hist"][p][k] for r in runs) / len(runs) for k in range(len(runs[0]["hist"][p]))]
                         for p in range(PHASES)]
            seed_l1 = max((l1(a["hist"], b["hist"]) for i, a in enumerate(runs) for b in runs[i + 1:]), default=0)
            summary[code] = dict(ke_mean=sum(kes) / len(kes), ke_spread=max(kes) - min(kes), mean_hist=mean_hist,
                                 seed_l1=seed_l1, speed=max(r["speed"] for r in runs), runs=runs)
        a, b = summary["LAMMPS"], summary["millfire"]
        between = l1(a["mean_hist"], b["mean_hist"])
        ke_diff = abs(a["ke_mean"] - b["ke_mean"])
        spread = max(a["ke_spread"], b["ke_spread"])
        best_by_procs = {str(p): max(r["speed_by_procs"][p] for r in per_code["LAMMPS"]) for p in process_counts}
        a["speed_by_procs"] = best_by_procs
        a["best_procs"] = int(max(best_by_procs, key=best_by_procs.get))
        results[model] = dict(codes=summary, ke_difference=ke_diff, ke_spread=spread, hist_l1_between=between,
                              hist_l1_within=max(a["seed_l1"], b["seed_l1"]), ratios_by_round=rounds,
                              ratio_median=statistics.median(rounds), constants=lammps, millfire_sets=sets)
        print(f"\n{model}: KE per grain  LAMMPS {a['ke_mean']:.4e} (spread {a['ke_spread']:.2e})  millfire "
              f"{b['ke_mean']:.4e} (spread {b['ke_spread']:.2e})  difference {ke_diff:.2e} "
              f"({'within' if ke_diff <= spread else 'beyond'} the spread)")
        print(f"{model}: axial histograms, mean L1 over {PHASES} phases: between the codes {between:.4f}, between "
              f"two seeds of one code up to {max(a['seed_l1'], b['seed_l1']):.4f}")
        print(f"{model}: speed  LAMMPS (best: {a['best_procs']} process(es)) {a['speed']:.4g}  millfire "
              f"({args.threads} thread(s)) {b['speed']:.4g} particle-steps/s  ratio {b['speed'] / a['speed']:.2f}; "
              f"by round {', '.join(f'{x:.2f}' for x in rounds)} (median {statistics.median(rounds):.2f})\n",
              flush=True)
    with open(args.json, "w") as f:
        json.dump(dict(started, args=vars(args), results=results), f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
