"""Where a benchmark's figures come from: the date (UTC), the checkout's commit ("-dirty" where
the source millfire is built from has uncommitted changes), the CPU and its cores. The
benchmarks take it before their runs and write it beside their results, for
scripts/benchmark_tables.py."""
import os
import subprocess
import time

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
SOURCE = ["CMakeLists.txt", "core", "kernels", "render", "benchmarks"]  # what millfire is built from


def first_line(cmd, cwd=ROOT):
    """The first line a command prints, stripped; "" where it cannot run or prints nothing."""
    try:
        return subprocess.run(cmd, capture_output=True, text=True, cwd=cwd).stdout.splitlines()[0].strip()
    except (OSError, IndexError):
        return ""


def provenance():
    commit = first_line(["git", "rev-parse", "--short", "HEAD"]) or "unknown"
    if first_line(["git", "status", "--porcelain", "-uno", "--"] + SOURCE):
        commit += "-dirty"
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
               "unknown CPU")
    return dict(date=time.strftime("%Y-%m-%d", time.gmtime()), commit=commit, cpu=cpu, cores=os.cpu_count())
