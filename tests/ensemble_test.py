#!/usr/bin/env python3
"""A sweep's runs shared among processes give the sweep's own tables.

The small case over two values of reaction.time_unit_s and three seeds (six runs, the
relaxation of each seed shared by its two values):
  - run again, a sweep takes every run from its records (OUT/runs/) and writes the same
    tables byte for byte; with one record removed it does that run alone;
  - as a job array, `--task 1/2` then `--task 2/2` into one directory: the first writes no
    tables (4 of 6 runs), the second writes the sweep's tables;
  - under `mpirun -np 2` (where millfire is built with MPI): both ranks run, rank 0 writes
    the sweep's tables; `millfire run` under MPI is refused in one line.
The runs' figures must equal the single process's; only the wall-time column may differ.

usage: ensemble_test.py MILLFIRE SOURCE_DIR [MPIEXEC]
"""
import os
import shutil
import subprocess
import sys
import tempfile


def run(command, env=None):
    r = subprocess.run(command, capture_output=True, text=True, env=env, timeout=600)
    return r.returncode, r.stdout, r.stderr


def figures(csv_path):
    """sweep_runs.csv without its last column (wall seconds)."""
    with open(csv_path) as f:
        return [",".join(line.rstrip("\n").split(",")[:-1]) for line in f]


def read(path):
    with open(path) as f:
        return f.read()


def main(millfire, source, mpiexec):
    problems = []

    def expect(ok, what):
        if not ok:
            problems.append(what)
            print("FAILED:", what)

    config = os.path.join(source, "configs", "small_test.toml")
    sweep = [millfire, "sweep", config, "--param", "reaction.time_unit_s", "--values", "1e-4,3e-4", "--seeds", "1-3",
             "--until", "0.03", "--threads", "1"]
    scratch = tempfile.mkdtemp(prefix="millfire_ensemble_")
    try:
        alone = os.path.join(scratch, "alone")
        rc, out, err = run(sweep + ["--out", alone])
        expect(rc == 0, f"the sweep alone exits 0 ({rc}): {err}")
        reference_csv, reference_md = read(os.path.join(alone, "sweep_runs.csv")), read(os.path.join(alone, "sweep.md"))
        reference_figures = figures(os.path.join(alone, "sweep_runs.csv"))
        expect(len(reference_csv.splitlines()) == 7, "six runs in sweep_runs.csv")
        # The tables hold figures, not only empty fields: some run reached 95 % ignited (which
        # one, and when, depends on the build's rounding: the runs are chaotic).
        t95 = [row.split(",")[7] for row in reference_figures[1:]]
        expect(any(t != "" for t in t95), f"a time to 95 % reached in sweep_runs.csv: {t95}")

        # Run again: every run from its record, the same tables byte for byte.
        rc, out, err = run(sweep + ["--out", alone])
        expect(rc == 0 and out.count("finished before") == 6, f"all six runs taken from their records: {out}")
        expect(read(os.path.join(alone, "sweep_runs.csv")) == reference_csv, "the same sweep_runs.csv again")
        expect(read(os.path.join(alone, "sweep.md")) == reference_md, "the same sweep.md again")
        # One record gone (a sweep stopped during that run): that run alone is done again.
        os.remove(os.path.join(alone, "runs", "reaction.time_unit_s=3e-4_seed-2.run"))
        rc, out, err = run(sweep + ["--out", alone])
        expect(rc == 0 and out.count("finished before") == 5, f"five runs taken from their records: {out}")
        expect("reaction.time_unit_s = 3e-4, seed 2 ..." in out, "the missing run is done again")
        expect(figures(os.path.join(alone, "sweep_runs.csv")) == reference_figures, "the same figures after the missing run")
        expect(read(os.path.join(alone, "sweep.md")) == reference_md, "the same sweep.md after the missing run")

        # A job array of two tasks.
        tasks = os.path.join(scratch, "tasks")
        rc, out, err = run(sweep + ["--out", tasks, "--task", "1/2"])
        expect(rc == 0 and "4 of 6 runs are done" in out, f"task 1 of 2 does its share: {rc} {out} {err}")
        expect(not os.path.exists(os.path.join(tasks, "sweep.md")), "no tables before every task is done")
        rc, out, err = run(sweep + ["--out", tasks, "--task", "2/2"])
        expect(rc == 0, f"task 2 of 2 exits 0: {err}")
        expect(figures(os.path.join(tasks, "sweep_runs.csv")) == reference_figures,
               "the tasks' sweep_runs.csv has the figures of the sweep alone")
        expect(read(os.path.join(tasks, "sweep.md")) == reference_md, "the tasks' sweep.md is the sweep's")
        for bad in ("0/2", "3/2", "1/0", "a/b", "1"):
            rc, out, err = run(sweep + ["--out", tasks, "--task", bad])
            expect(rc == 2 and err.count("\n") == 1 and "--task" in err, f"--task {bad} refused in one line: {err}")

        if mpiexec:
            env = dict(os.environ)
            if os.geteuid() == 0:  # Open MPI refuses root unless told
                env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
            launch = [mpiexec, "-np", "2", "--oversubscribe"]
            ranks = os.path.join(scratch, "ranks")
            rc, out, err = run(launch + sweep + ["--out", ranks], env)
            expect(rc == 0, f"mpirun -np 2 millfire sweep exits 0 ({rc}): {out} {err}")
            expect("[rank 0 of 2]" in out and "[rank 1 of 2]" in out, f"both ranks ran: {out}")
            expect(figures(os.path.join(ranks, "sweep_runs.csv")) == reference_figures,
                   "the ranks' sweep_runs.csv has the figures of the sweep alone")
            expect(read(os.path.join(ranks, "sweep.md")) == reference_md, "the ranks' sweep.md is the sweep's")
            expect(out.count("millfire: sweep table in") == 1, "one rank reports the table")
            rc, out, err = run(launch + [millfire, "run", config, "--out", os.path.join(scratch, "r")], env)
            expect(rc == 2 and "under MPI" in err, f"millfire run under MPI is refused: {rc} {err}")
        else:
            print("mpirun not used: millfire is built without MPI")
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    print(f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else ""))
