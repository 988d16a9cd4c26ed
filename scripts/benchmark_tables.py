#!/usr/bin/env python3
"""The documents' results tables, made from the benchmarks' JSON.

    scripts/benchmark_tables.py step STEP.json [--friction STEP_FRICTION.json] [--update FILE ...]
    scripts/benchmark_tables.py peer PEER.json [--update FILE ...]
    scripts/benchmark_tables.py friction FRICTION_COMPARISON.json [--update FILE ...]
    scripts/benchmark_tables.py shared SHARED_MACHINE.json [--update FILE ...]

`step` reads what `millfire_step_benchmark --json` writes: ns per particle-step for every
backend and thread count at each N, and the device memory per grain; with --friction, a
second run of the benchmark with friction on (its `--set` assignments named in the
table's heading) adds its columns. `peer` reads what `benchmarks/peer/run_peer_benchmark.sh
--json` writes: the codes' best rates and their ratio. `friction` reads what
`benchmarks/peer/run_friction_comparison.py --json` writes: per contact model, what the two
codes compute (kinetic energy, axial distribution) and how fast. `shared` reads what
`benchmarks/shared_machine.py --json` writes: a run's wall time alone and beside busy
processes, by the way it uses its threads.

The table is printed; with --update, each FILE's block between the lines

    <!-- benchmark_tables.py KIND: generated, do not edit -->
    <!-- end of benchmark_tables.py KIND -->

is replaced by it (KIND is `step`, `peer`, `friction` or `shared`), so that a figure is replaced by rerunning the
benchmark and this script, never by hand. A FILE without the block is an error.
"""
import argparse
import json
import re
import statistics
import sys


def begin_marker(kind):
    return f"<!-- benchmark_tables.py {kind}: generated, do not edit -->"


def end_marker(kind):
    return f"<!-- end of benchmark_tables.py {kind} -->"


def size_label(n):
    """5000 -> 5e3, 2000000 -> 2e6 (the configs' names)."""
    exponent = len(str(n)) - 1
    mantissa = n / 10**exponent
    return f"{mantissa:g}e{exponent}"


def column_label(backend, threads):
    names = {"serial": "Serial", "openmp": "OpenMP", "cuda": "CUDA"}
    name = names.get(backend, backend)
    if backend == "openmp":
        return f"{name}, {threads} thread{'s' if threads != 1 else ''}"
    return name


def provenance(doc):
    return (f"{doc.get('date', 'undated')}, commit {doc.get('commit', 'unknown')}, {doc.get('cpu', 'unknown CPU')} "
            f"({doc.get('cores', '?')} cores), Kokkos {doc.get('kokkos', '?')}")


BACKEND_ORDER = {"serial": 0, "openmp": 1, "cuda": 2}


def columns_of(doc):
    """(backend, threads) of the rows: Serial, OpenMP by thread count, CUDA, then others."""
    keys = {(row["backend"], row["threads"]) for row in doc["rows"]}
    return sorted(keys, key=lambda k: (BACKEND_ORDER.get(k[0], len(BACKEND_ORDER)), k[0], k[1]))


def sets_text(sets):
    """contact.A.friction=0.5, contact.B.friction=0.5 -> `friction = 0.5` on contact.A, B."""
    groups = {}  # (key, value) -> the tables that set it, in order
    for assignment in sets:
        path, _, value = assignment.partition("=")
        table, _, key = path.rpartition(".")
        groups.setdefault((key, value), []).append(table)
    if not groups:
        return "no --set"
    parts = []
    for (key, value), names in groups.items():
        prefix = names[0].rpartition(".")[0]
        if all(n.rpartition(".")[0] == prefix for n in names) and prefix:
            where = prefix + "." + ", ".join(n.rpartition(".")[2] for n in names)
        else:
            where = ", ".join(names)
        parts.append(f"`{key} = {value}` on {where}")
    return "; ".join(parts)


def step_table(plain, friction=None):
    columns = columns_of(plain)
    sizes = sorted({row["particles"] for row in plain["rows"]})

    def rows_by(doc):
        return {(r["particles"], r["backend"], r["threads"]): r for r in doc["rows"]}

    mine = rows_by(plain)
    theirs = rows_by(friction) if friction else {}
    friction_columns = columns_of(friction) if friction else []
    header = ["N"] + [column_label(*c) for c in columns] + ["memory per grain"]
    if friction:
        header += [column_label(*c) + ", friction" for c in friction_columns] + ["memory per grain, friction"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for n in sizes:
        cells = [size_label(n)]
        for c in columns:
            r = mine.get((n, *c))
            cells.append(f"{r['ns_per_particle_step']:.3g}" if r else "-")
        any_row = next((mine[(n, *c)] for c in columns if (n, *c) in mine), None)
        cells.append(f"{any_row['bytes_per_particle']:.0f} B" if any_row else "-")
        if friction:
            for c in friction_columns:
                r = theirs.get((n, *c))
                cells.append(f"{r['ns_per_particle_step']:.3g}" if r else "-")
            any_row = next((theirs[(n, *c)] for c in friction_columns if (n, *c) in theirs), None)
            cells.append(f"{any_row['bytes_per_particle']:.0f} B" if any_row else "-")
        lines.append("| " + " | ".join(cells) + " |")
    caption = (f"`millfire_step_benchmark` (a stirred gas, the reaction burning, each backend checked against "
               f"Serial): nanoseconds per particle-step, the median run of each case, and bytes of device memory per "
               f"grain; {provenance(plain)}")
    if friction:
        caption += f"; the friction columns with {sets_text(friction.get('sets', []))}"
        if friction.get("commit") != plain.get("commit") or friction.get("date") != plain.get("date"):
            caption += f" ({provenance(friction)})"
    return caption + ":\n\n" + "\n".join(lines) + "\n"


def peer_table(doc):
    machine = doc.get("machine", {})
    millfire = doc.get("millfire", {})
    system = doc.get("system", {})
    lammps = doc.get("lammps_best")
    best = doc.get("millfire_openmp2_best")
    if not lammps or not best:
        raise SystemExit("benchmark_tables.py: the peer JSON has no LAMMPS best or no millfire 2-thread best")

    def rates(t):
        return ", ".join(f"{x:.3g}" for x in t["particle_steps_per_s_rounds"])

    by_round = doc.get("ratios_by_round") or []
    median = doc.get("ratio_median_of_rounds")
    lines = [
        "| LAMMPS best | particle-steps/s (rounds) | millfire 2 threads best | particle-steps/s (rounds) | ratio "
        "| by round (median) |",
        "|---|---|---|---|---|---|",
        f"| {lammps['processes']} processes, skin {lammps['skin_mm']:g} mm "
        f"| {lammps['particle_steps_per_s_best']:.3g} ({rates(lammps)}) "
        f"| {best['variant']}, skin {best['skin_mm']:g} mm "
        f"| {best['particle_steps_per_s_best']:.3g} ({rates(best)}) "
        f"| **{doc['ratio_millfire_openmp2_over_lammps_best']:.2f}** "
        f"| {', '.join(f'{x:.2f}' for x in by_round)}" + (f" ({median:.2f})" if median else "") + " |",
    ]
    caption = (f"millfire on 2 OpenMP threads against LAMMPS `gran/hooke` (`run_peer_benchmark.sh`), particle-steps "
               f"per second: {system.get('particles', '?')} grains in the shaken vial, {system.get('timed_steps', '?')} "
               f"timed steps after "
               f"{system.get('settle_steps', '?')} settling steps, best of {system.get('rounds', '?')} rounds; "
               f"{doc.get('date', 'undated')}, commit {millfire.get('repo_head_now', 'unknown')}, "
               f"{machine.get('cpu', 'unknown CPU')} ({machine.get('cores', '?')} cores), LAMMPS "
               f"{doc.get('lammps', {}).get('version', '?')}")
    return caption + ":\n\n" + "\n".join(lines) + "\n"


def friction_table(doc):
    args = doc.get("args", {})
    lines = [
        "| model | KE per grain, LAMMPS (spread) | KE per grain, millfire (spread) | axial L1 between codes "
        "| largest L1 between seeds | LAMMPS best, particle-steps/s | millfire | ratio | by round (median) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for model, r in doc["results"].items():
        lammps, millfire = r["codes"]["LAMMPS"], r["codes"]["millfire"]
        rounds = ", ".join(f"{x:.2f}" for x in r["ratios_by_round"])
        lines.append(f"| {model} | {lammps['ke_mean']:.4e} J ({lammps['ke_spread']:.2g}) "
                     f"| {millfire['ke_mean']:.4e} J ({millfire['ke_spread']:.2g}) | {r['hist_l1_between']:.4f} "
                     f"| {r['hist_l1_within']:.4f} | {lammps['speed']:.3g} ({lammps['best_procs']} process(es)) "
                     f"| {millfire['speed']:.3g} | **{millfire['speed'] / lammps['speed']:.2f}** "
                     f"| {rounds} ({r['ratio_median']:.2f}) |")
    procs = str(args.get("lammps_procs", "?")).replace(",", ", ")
    caption = (f"mu = {args.get('mu', '?'):g}, {args.get('particles', '?')} grains, seeds {args.get('seeds', '?')} "
               f"(one round each: LAMMPS on {procs} process(es), then millfire), {args.get('steps', '?')} shaken steps "
               f"after {args.get('settle', '?')} settling steps; millfire on {args.get('threads', '?')} OpenMP "
               f"threads; {doc.get('date', 'undated')}, commit {doc.get('commit', 'unknown')}, "
               f"{doc.get('cpu', 'unknown CPU')} ({doc.get('cores', '?')} cores), LAMMPS "
               f"{doc.get('lammps_version', '?')}")
    return caption + ":\n\n" + "\n".join(lines) + "\n"


def shared_table(doc):
    ways = doc["ways"]
    one = ways[-1]  # the one-thread run, the reference of each load
    header = ["busy processes beside it"] + [f"{w}, s" for w in ways] + [f"{w} against 1 thread" for w in ways[:-1]]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for load, by_way in doc["results"].items():
        median = {w: statistics.median(r["wall_s"] for r in by_way[w]) for w in ways}
        cells = [load] + [f"{median[w]:.2f}" for w in ways] + [f"{median[one] / median[w]:.2f}x" for w in ways[:-1]]
        lines.append("| " + " | ".join(cells) + " |")
    caption = (f"`benchmarks/shared_machine.py`: a whole run of `{doc.get('config', '?')}` ({doc.get('settle_s', '?'):g} "
               f"s of settling, {doc.get('until_s', '?'):g} s shaken), wall time in s, the median of "
               f"{doc.get('rounds', '?')} alternating rounds, alone and beside busy processes (an endless loop each); "
               f"{doc.get('date', 'undated')}, commit {doc.get('commit', 'unknown')}, {doc.get('cpu', 'unknown CPU')} "
               f"({doc.get('cores', '?')} cores)")
    return caption + ":\n\n" + "\n".join(lines) + "\n"


def update(path, kind, table):
    text = open(path).read()
    pattern = re.compile(re.escape(begin_marker(kind)) + r"\n.*?" + re.escape(end_marker(kind)), re.S)
    if not pattern.search(text):
        raise SystemExit(f"benchmark_tables.py: {path} has no '{begin_marker(kind)}' ... '{end_marker(kind)}' block")
    replaced = pattern.sub(lambda _: begin_marker(kind) + "\n" + table + end_marker(kind), text, count=1)
    with open(path, "w") as f:
        f.write(replaced)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("kind", choices=["step", "peer", "friction", "shared"])
    ap.add_argument("json")
    ap.add_argument("--friction", help="step: a second step benchmark JSON, with friction on")
    ap.add_argument("--update", nargs="*", default=[], help="files whose generated block is replaced")
    args = ap.parse_args(argv)
    doc = json.load(open(args.json))
    if args.kind == "step":
        table = step_table(doc, json.load(open(args.friction)) if args.friction else None)
    elif args.kind == "peer":
        table = peer_table(doc)
    elif args.kind == "shared":
        table = shared_table(doc)
    else:
        table = friction_table(doc)
    print(table, end="")
    for path in args.update:
        update(path, args.kind, table)


if __name__ == "__main__":
    main(sys.argv[1:])
