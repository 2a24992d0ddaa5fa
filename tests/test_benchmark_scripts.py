"""The measurement scripts that the README quotes still run and print the lines it names."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_env_benchmark_throughput_part_prints_its_ratios():
    command = [sys.executable, str(ROOT / "benchmarks" / "env.py"), "--part", "throughput",
               "--steps", "3", "--quick"]  # fmt: skip
    proc = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr[-2000:]
    lines = proc.stdout.splitlines()
    for prefix in ("ratio native4096/sync16 ", "single_vs_pendulum ", "overhead_vs_gemm rigid ",
                   "overhead_vs_gemm elastic ", "gemm_bound_steps_per_s rigid ",
                   "gemm_bound_steps_per_s elastic ", "elastic_reduced_vs_unreduced ",
                   "vector_steps_per_s_elastic ", "vector_steps_per_s "):  # fmt: skip
        (line,) = [x for x in lines if x.startswith(prefix)]
        assert float(line.split()[-1]) > 0.0, line
    (states,) = [x for x in lines if x.startswith("elastic_states ")]
    reduced, unreduced = int(states.split()[1]), int(states.split()[3].rstrip(")"))
    assert reduced < unreduced
    assert lines[-1].startswith("vector_steps_per_s ")


def test_side_by_side_full_fidelity_benchmark_compares_two_trees():
    # the same tree twice: its two workers fly the same trajectories, bit for bit
    command = [sys.executable, str(ROOT / "benchmarks" / "env_full_ab.py"), str(ROOT), str(ROOT),
               "--elastic", "--steps", "3", "--rounds", "1"]  # fmt: skip
    proc = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr[-2000:]
    lines = proc.stdout.splitlines()
    (speedup,) = [x for x in lines if x.startswith("speedup ")]
    assert float(speedup.split()[-1]) > 0.0
    assert lines[-1] == "max_relative_difference 0"
