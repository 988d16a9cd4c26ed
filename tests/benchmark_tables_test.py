#!/usr/bin/env python3
"""scripts/benchmark_tables.py makes the documents' results tables from the benchmarks'
JSON, and the tables in the README and docs are the ones it makes from the JSON in
benchmarks/results/ (a figure edited by hand, or a JSON replaced without its table, fails).

    benchmark_tables_test.py SOURCE_DIR
"""
import importlib.util
import os
import sys
import tempfile
import unittest

SOURCE = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
spec = importlib.util.spec_from_file_location("benchmark_tables", os.path.join(SOURCE, "scripts", "benchmark_tables.py"))
tables = importlib.util.module_from_spec(spec)
spec.loader.exec_module(tables)


def row(n, backend, threads, ns, bytes_per_particle=180.0):
    return {"backend": backend, "threads": threads, "particles": n, "ns_per_particle_step": ns,
            "bytes_per_particle": bytes_per_particle}


STEP = {"date": "2026-01-02", "commit": "abc1234", "cpu": "Some CPU", "cores": 2, "kokkos": "3.4.1", "sets": [],
        "rows": [row(5000, "serial", 1, 47.04), row(5000, "openmp", 1, 49.4), row(5000, "openmp", 2, 31.96),
                 row(50000, "openmp", 2, 30.5, 178.2), row(50000, "serial", 1, 50.2, 178.2)]}
FRICTION = dict(STEP, sets=["contact.particle_particle.friction=0.5"],
                rows=[row(5000, "openmp", 2, 44.0, 575.0), row(50000, "openmp", 2, 43.0, 570.0)])
PEER = {"date": "2026-01-03", "system": {"particles": 6000, "timed_steps": 20000, "settle_steps": 24000, "rounds": 3},
        "machine": {"cpu": "Some CPU", "cores": 2}, "millfire": {"repo_head_now": "def5678"},
        "lammps": {"version": "7 Jan 2022"},
        "lammps_best": {"processes": 2, "skin_mm": 0.4, "particle_steps_per_s_best": 7.83e6,
                        "particle_steps_per_s_rounds": [6.79e6, 7.83e6, 7.62e6]},
        "millfire_openmp2_best": {"variant": "openmp", "skin_mm": 0.3, "particle_steps_per_s_best": 2.4e7,
                                  "particle_steps_per_s_rounds": [2.16e7, 1.2e7, 2.4e7]},
        "ratio_millfire_openmp2_over_lammps_best": 3.065, "ratios_by_round": [3.18, 1.53, 3.15],
        "ratio_median_of_rounds": 3.15}


class StepTable(unittest.TestCase):
    def test_a_row_per_size_and_a_column_per_backend_in_the_order_run(self):
        text = tables.step_table(STEP)
        lines = text.splitlines()
        self.assertIn("2026-01-02, commit abc1234, Some CPU (2 cores), Kokkos 3.4.1", lines[0])
        self.assertEqual(lines[2], "| N | Serial | OpenMP, 1 thread | OpenMP, 2 threads | memory per grain |")
        self.assertEqual(lines[4], "| 5e3 | 47 | 49.4 | 32 | 180 B |")
        self.assertEqual(lines[5], "| 5e4 | 50.2 | - | 30.5 | 178 B |")
        self.assertEqual(len(lines), 6)

    def test_the_friction_columns_name_their_sets(self):
        text = tables.step_table(STEP, FRICTION)
        self.assertIn("the friction columns with `friction = 0.5` on contact.particle_particle", text.splitlines()[0])
        self.assertIn("| 5e3 | 47 | 49.4 | 32 | 180 B | 44 | 575 B |", text)


class SetsText(unittest.TestCase):
    def test_one_key_on_several_tables_is_said_once(self):
        self.assertEqual(tables.sets_text(["contact.a.friction=0.5", "contact.b.friction=0.5", "run.seed=3"]),
                         "`friction = 0.5` on contact.a, b; `seed = 3` on run")
        self.assertEqual(tables.sets_text([]), "no --set")


class PeerTable(unittest.TestCase):
    def test_the_best_of_each_code_and_their_ratio(self):
        text = tables.peer_table(PEER)
        self.assertIn("6000 grains in the shaken vial, 20000 timed steps after 24000 settling steps, best of 3 rounds; "
                      "2026-01-03, commit def5678", text)
        self.assertIn("| 2 processes, skin 0.4 mm | 7.83e+06 (6.79e+06, 7.83e+06, 7.62e+06) | openmp, skin 0.3 mm "
                      "| 2.4e+07 (2.16e+07, 1.2e+07, 2.4e+07) | **3.06** | 3.18, 1.53, 3.15 (3.15) |", text)


def code(ke, spread, speed):
    return {"ke_mean": ke, "ke_spread": spread, "speed": speed}


COMPARISON = {"date": "2026-01-04", "commit": "0123abc", "cpu": "Some CPU", "cores": 2, "lammps_version": "29 Sep 2021",
              "args": {"mu": 0.5, "particles": 6000, "seeds": "1,2,3", "steps": 40000, "settle": 24000,
                       "lammps_procs": "1,2", "threads": 2},
              "results": {"hooke": {"codes": {"LAMMPS": dict(code(1.7405e-6, 4.1e-9, 9.94e6), best_procs=2),
                                              "millfire": code(1.7416e-6, 8.4e-9, 2.2e7)},
                                    "hist_l1_between": 0.01534, "hist_l1_within": 0.02471,
                                    "ratios_by_round": [2.1, 2.25, 1.5], "ratio_median": 2.1}}}


class FrictionTable(unittest.TestCase):
    def test_a_row_per_model_with_both_codes_and_their_ratios(self):
        text = tables.friction_table(COMPARISON)
        self.assertIn("mu = 0.5, 6000 grains, seeds 1,2,3 (one round each: LAMMPS on 1, 2 process(es), then "
                      "millfire), 40000 shaken steps after 24000 settling steps; millfire on 2 OpenMP threads; "
                      "2026-01-04, commit 0123abc", text)
        self.assertIn("| hooke | 1.7405e-06 J (4.1e-09) | 1.7416e-06 J (8.4e-09) | 0.0153 | 0.0247 "
                      "| 9.94e+06 (2 process(es)) | 2.2e+07 | **2.21** | 2.10, 2.25, 1.50 (2.10) |", text)


def wall(*seconds):
    return [{"wall_s": x} for x in seconds]


SHARED = {"date": "2026-01-05", "commit": "4567def", "cpu": "Some CPU", "cores": 2,
          "config": "benchmarks/peer/millfire_vial.toml", "until_s": 0.1, "settle_s": 0.05, "rounds": 3,
          "ways": ["2 threads (default)", "2 threads, --fixed-threads", "1 thread"],
          "results": {"0": {"2 threads (default)": wall(3.0, 3.2, 3.1), "2 threads, --fixed-threads": wall(3.0, 2.9, 3.1),
                            "1 thread": wall(4.6, 4.7, 4.5)},
                      "1": {"2 threads (default)": wall(4.8, 4.9, 5.0), "2 threads, --fixed-threads": wall(19, 17, 18),
                            "1 thread": wall(4.6, 4.6, 4.6)}}}


class SharedTable(unittest.TestCase):
    def test_a_row_per_load_with_the_median_of_each_way_and_its_speed_against_one_thread(self):
        lines = tables.shared_table(SHARED).splitlines()
        self.assertIn("the median of 3 alternating rounds", lines[0])
        self.assertIn("2026-01-05, commit 4567def, Some CPU (2 cores)", lines[0])
        self.assertEqual(lines[4], "| 0 | 3.10 | 3.00 | 4.60 | 1.48x | 1.53x |")
        self.assertEqual(lines[5], "| 1 | 4.90 | 18.00 | 4.60 | 0.94x | 0.26x |")


class Update(unittest.TestCase):
    def test_only_the_block_is_replaced(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "doc.md")
            with open(path, "w") as f:
                f.write(f"before\n{tables.begin_marker('step')}\nold table\n{tables.end_marker('step')}\nafter\n")
            tables.update(path, "step", "new table\n")
            self.assertEqual(open(path).read(),
                             f"before\n{tables.begin_marker('step')}\nnew table\n{tables.end_marker('step')}\nafter\n")

    def test_a_file_without_the_block_is_refused(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "doc.md")
            with open(path, "w") as f:
                f.write("no block here\n")
            with self.assertRaises(SystemExit):
                tables.update(path, "step", "table\n")


def generated_block(path, kind):
    text = open(path).read()
    begin, end = tables.begin_marker(kind), tables.end_marker(kind)
    if text.count(begin) != 1 or text.count(end) != 1:
        raise AssertionError(f"{path}: expected one generated {kind} block")
    return text[text.index(begin) + len(begin) + 1:text.index(end)]


class TheDocumentsTables(unittest.TestCase):
    """The README's and the docs' tables are the committed JSON's, as the script makes them."""

    def results(self, name):
        import json
        return json.load(open(os.path.join(SOURCE, "benchmarks", "results", name)))

    def test_the_step_tables(self):
        want = tables.step_table(self.results("step_benchmark.json"), self.results("step_benchmark_friction.json"))
        for doc in ["README.md", "docs/performance.md"]:
            self.assertEqual(generated_block(os.path.join(SOURCE, doc), "step"), want, doc)

    def test_the_peer_table(self):
        want = tables.peer_table(self.results("peer_benchmark.json"))
        for doc in ["README.md", "docs/peer-benchmark.md"]:
            self.assertEqual(generated_block(os.path.join(SOURCE, doc), "peer"), want, doc)

    def test_the_friction_table(self):
        want = tables.friction_table(self.results("friction_comparison.json"))
        self.assertEqual(generated_block(os.path.join(SOURCE, "docs/peer-benchmark.md"), "friction"), want)

    def test_the_shared_machine_table(self):
        want = tables.shared_table(self.results("shared_machine.json"))
        self.assertEqual(generated_block(os.path.join(SOURCE, "docs/performance.md"), "shared"), want)


if __name__ == "__main__":
    unittest.main()
