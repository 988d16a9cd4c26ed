#!/usr/bin/env python3
"""millfire on a machine shared with other work: a run alone and beside busy processes.

    benchmarks/shared_machine.py [--millfire PATH] [--config TOML] [--until S] [--busy 0,1,2]
        [--rounds 3] [--threads N] [--workdir DIR] [--json PATH]

Runs the config (benchmarks/peer/millfire_vial.toml by default: 6000 grains shaken, no ball)
to --until seconds of simulated time, its settling cut to --settle seconds, with no output
but the summary, three ways: the default run on N threads (all cores by default), the same
with --fixed-threads (every OpenMP thread on every step), and one thread. Each runs alone
and beside 1, 2, ... busy processes (an endless loop each, started before the run and
stopped after it), the three ways in turn in every round so that a drift of the machine
touches them alike. Prints, per load and way, the median over the rounds of the whole run's
wall time (start, settling, shaking, summary) and the one-thread run's wall time beside the
same load over it (above 1: faster than one thread); --json writes the rounds with the
provenance for scripts/benchmark_tables.py shared.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

from provenance import provenance

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..")


def busy_processes(count):
    return [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(count)]


def run_once(args, way, workdir, tag):
    out = os.path.join(workdir, tag)
    command = [args.millfire, "--threads", str(way["threads"])] + way["flags"] + [
        "run", args.config, "--until", str(args.until), "--quiet", "--out", out,
        "--set", f"settling.max_time_s={args.settle}", "--set", "render.enabled=false"]
    start = time.monotonic()
    done = subprocess.run(command, capture_output=True, text=True)
    wall = time.monotonic() - start
    if done.returncode != 0:
        raise SystemExit(f"shared_machine.py: {' '.join(command)} failed:\n{done.stderr}")
    summary = json.load(open(os.path.join(out, "summary.json")))
    shutil.rmtree(out)
    return dict(wall_s=wall, shaking_steps_per_s=summary["steps_per_second"],
                one_thread=summary.get("fraction_of_steps_on_one_thread"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--millfire", default=os.path.join(ROOT, "build", "core", "millfire"))
    ap.add_argument("--config", default=os.path.join(HERE, "peer", "millfire_vial.toml"))
    ap.add_argument("--until", type=float, default=0.1, help="simulated shaking, s")
    ap.add_argument("--settle", type=float, default=0.05, help="settling.max_time_s")
    ap.add_argument("--busy", default="0,1,2", help="busy processes beside the run, comma-separated")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    ap.add_argument("--workdir")
    ap.add_argument("--json")
    args = ap.parse_args()
    loads = [int(b) for b in args.busy.split(",")]
    ways = [dict(name=f"{args.threads} threads (default)", threads=args.threads, flags=[]),
            dict(name=f"{args.threads} threads, --fixed-threads", threads=args.threads, flags=["--fixed-threads"]),
            dict(name="1 thread", threads=1, flags=[])]
    started = provenance()  # the source as the runs find it
    workdir = args.workdir or tempfile.mkdtemp(prefix="millfire-shared-")
    results = {str(load): {w["name"]: [] for w in ways} for load in loads}
    for r in range(args.rounds):
        for load in loads:
            busy = busy_processes(load)
            try:
                time.sleep(0.5)
                order = ways if r % 2 == 0 else list(reversed(ways))
                for way in order:
                    got = run_once(args, way, workdir, f"r{r}-b{load}-{way['threads']}{len(way['flags'])}")
                    results[str(load)][way["name"]].append(got)
                    print(f"round {r + 1}, beside {load} busy: {way['name']}: {got['wall_s']:.2f} s", file=sys.stderr)
            finally:
                for p in busy:
                    p.kill()
                    p.wait()
    doc = dict(started, config=os.path.relpath(args.config, ROOT), until_s=args.until, settle_s=args.settle,
               rounds=args.rounds, ways=[w["name"] for w in ways], results=results)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(doc, f, indent=1)
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import benchmark_tables
    print(benchmark_tables.shared_table(doc), end="")


if __name__ == "__main__":
    main()
