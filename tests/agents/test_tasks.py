"""agents/train.py and agents/evaluate.py on every task: the elastic env ids, domain
randomisation from the env file, and ``--compare`` with the MPC, the oracle and the protocol's
table. Short runs with small networks: they test the plumbing, not the learning.
"""

from __future__ import annotations

import csv
import importlib.util
from pathlib import Path

import numpy as np
import pytest
import yaml

pytest.importorskip("stable_baselines3")

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"


def _load(name: str):
    spec = importlib.util.spec_from_file_location(f"tasks_{name}", ROOT / "agents" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


train = _load("train")
evaluate = _load("evaluate")


def small(tmp: Path, source: str, **extra) -> Path:
    """A copy of a shipped PPO config with a small network and short rollouts."""
    data = yaml.safe_load((CONFIGS / source).read_text())
    (env_id,) = data
    data[env_id].update(
        policy_kwargs="dict(net_arch=[16, 16])", n_steps=64, batch_size=64, n_epochs=1, **extra
    )
    path = tmp / source
    path.write_text(yaml.safe_dump(data))
    return path


def args(config: Path, out: Path, steps: int, *more: str) -> list[str]:
    return [
        "--algo", "ppo", "--config", str(config), "--timesteps", str(steps), "--seed", "1",
        "--out", str(out), "--n-envs", "2", "--eval-freq", "0", "--checkpoint-freq", "0",
        "--no-progress", *more,
    ]  # fmt: skip


@pytest.fixture(scope="module")
def elastic_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("elastic")
    out = tmp / "run"
    assert train.main(args(small(tmp, "ppo_aeroelastic.yaml"), out, 256)) == 0
    return out


@pytest.mark.parametrize(
    "source, env_id, mach",
    [
        ("ppo_aeroelastic.yaml", "gustenv/AeroelasticGustAlleviation-v0", 0.5),
        ("ppo_flutter.yaml", "gustenv/FlutterSuppression-v0", 0.66),
    ],
)
def test_the_config_files_env_id_picks_the_task(tmp_path, source, env_id, mach):
    out = tmp_path / "run"
    assert train.main(args(small(tmp_path, source), out, 128)) == 0
    resolved = yaml.safe_load((out / "config.yaml").read_text())
    assert resolved["env_id"] == env_id
    env = resolved["env_config"]
    # the task's preset: the elastic section at its flight condition, reward on the loads
    assert env["structure"]["pitch_frequency"] == pytest.approx(9.839)
    assert env["mach"] == pytest.approx(mach)
    assert env["reward_cl"] == 0.0 and env["reward_bending"] == 1.0
    if source == "ppo_aeroelastic.yaml":  # env_kwargs' episode_steps replaces the duration
        assert env["episode_duration"] is None and env["episode_steps"] == 400
    else:  # the preset's 3 s: the open loop needs more than 1000 steps to reach a limit
        assert env["episode_duration"] == 3.0 and env["episode_steps"] is None
    assert resolved["hyperparameters"]["frame_stack"] == 4


def test_a_randomization_block_trains_on_randomised_envs(tmp_path):
    env_file = tmp_path / "env.yaml"
    env_file.write_text(
        "mach: 0.5\nepisode_steps: 40\nair_data: true\n"
        "randomization:\n  mach: [0.4, 0.6]\n  mach_resolution: 0.1\n"
        "  delay_steps: [0, 1]\n  sensor_noise: [0, 1]\n"
    )
    out = tmp_path / "run"
    argv = args(small(tmp_path, "ppo.yaml"), out, 128, "--env-config", str(env_file))
    assert train.main(argv) == 0
    resolved = yaml.safe_load((out / "config.yaml").read_text())
    assert resolved["env_config"]["randomization"]["mach"] == [0.4, 0.6]
    assert resolved["env_config"]["air_data"] is True
    # the built envs draw the flight condition per episode
    r = train.build_randomization([("f", yaml.safe_load(env_file.read_text()))])
    assert r.mach_grid(0.5).tolist() == [0.4, 0.5, 0.6]


@pytest.mark.parametrize(
    "block, message",
    [
        ("randomization:\n  mach_range: [0.3, 0.5]\n", "unknown randomization field"),
        ("randomization:\n  rate_factor: [0.0, 1.0]\n", "rate_factor"),
    ],
)
def test_a_bad_randomization_block_names_the_file_and_field(tmp_path, capsys, block, message):
    env_file = tmp_path / "env.yaml"
    env_file.write_text("mach: 0.5\n" + block)
    argv = args(small(tmp_path, "ppo.yaml"), tmp_path / "run", 64, "--env-config", str(env_file))
    assert train.main(argv) == 2
    err = capsys.readouterr().err
    assert str(env_file) in err and message in err
    assert not (tmp_path / "run").exists()  # refused before anything is written


def test_an_elastic_policy_is_scored_on_elastic_suites_only(elastic_run, tmp_path, capsys):
    argv = [str(elastic_run), "--suite", "smoke", "--out", str(tmp_path / "e"), "--no-plots"]
    assert evaluate.main(argv) == 2
    assert "AeroelasticGustAlleviation-v0" in capsys.readouterr().err


def test_compare_runs_mpc_and_the_oracle_and_writes_the_protocol_table(elastic_run, tmp_path):
    out = tmp_path / "eval"
    argv = [
        str(elastic_run), "--suite", "aeroelastic-smoke", "--out", str(out), "--compare",
        "--controllers", "zero,lqg,mpc,oracle", "--no-plots", "--no-progress",
    ]  # fmt: skip
    assert evaluate.main(argv) == 0
    rows = list(csv.DictReader((out / "results.csv").open()))
    names = {r["controller"] for r in rows}
    assert {"zero", "lqg", "mpc", "oracle", elastic_run.name} <= names
    gap = {r["controller"]: float(r["optimality_gap"]) for r in rows}
    assert gap["oracle"] == 0.0
    # the oracle is a lower bound of every controller's J on the same case
    assert all(g >= -1e-6 for n, g in gap.items() if np.isfinite(g))
    assert (out / "oracle.csv").is_file()
    table = (out / "protocol.md").read_text()
    assert "IQM optimality gap" in table and "peak bending red." in table
    assert "| ppo (1 runs) | 1 |" in table


def test_default_compare_list_has_every_design_and_the_oracle():
    names = evaluate.COMPARE_DEFAULT.split(",")
    assert {"pid", "feedforward", "lqg", "mpc", "oracle"} <= set(names)


def test_robustness_flies_the_policy_under_the_named_perturbations(tmp_path):
    out = tmp_path / "rob"
    run = ROOT / "agents" / "reference" / "ppo-cs25-1m"
    argv = [
        str(run), "--suite", "smoke", "--robustness", "delay-1", "--out", str(out),
        "--compare", "--controllers", "zero", "--no-plots", "--no-progress",
    ]  # fmt: skip
    assert evaluate.main(argv) == 0
    rows = list(csv.DictReader((out / "results.csv").open()))
    assert {r["perturbation"] for r in rows} == {"nominal", "delay-1"}
    assert {r["controller"] for r in rows} >= {"zero", "ppo-cs25-1m"}
    # a rerun into the folder with other perturbations would mix tables: refused
    argv[argv.index("delay-1")] = "sensor-noise"
    assert evaluate.main(argv) == 2


@pytest.mark.parametrize(
    "name, suite",
    [("ppo-aeroelastic-1m", "aeroelastic-smoke"), ("ppo-flutter-300k", "flutter-smoke")],
)
def test_the_committed_elastic_reference_policies(tmp_path, name, suite):
    """Each elastic task's small committed PPO policy evaluates in one command and does its job:
    on the gust it reduces the peak bending load, beyond its flutter speed it holds the section
    for the whole case, where the open loop reaches a limit and the episode ends."""
    out = tmp_path / "eval"
    argv = [
        str(ROOT / "agents" / "reference" / name), "--suite", suite, "--out", str(out),
        "--compare", "--controllers", "zero", "--no-plots", "--no-progress",
    ]  # fmt: skip
    assert evaluate.main(argv) == 0
    rows = {r["controller"]: r for r in csv.DictReader((out / "results.csv").open())}
    policy, zero = rows[name], rows["zero"]
    assert policy["failed"].lower() in ("false", "0")
    assert float(policy["peak_bending"]) < 0.8 * float(zero["peak_bending"])
    if suite == "flutter-smoke":
        assert zero["terminated"].lower() == "true"  # the case is long enough to diverge
        assert policy["terminated"].lower() == "false"
        assert int(policy["steps"]) > int(zero["steps"])


def test_robustness_table_pools_the_seeds(tmp_path, capsys):
    table = _load("robustness_table")
    path = tmp_path / "results.csv"
    head = "case,controller,cost,failed,terminated,perturbation,diverged,actuator_cycling\n"
    path.write_text(
        head
        + "a,uncontrolled,9,false,false,nominal,false,false\n"
        + "a,lqg,2.0,false,false,nominal,false,false\n"
        + "a,ppo-s0,1.0,false,false,nominal,false,false\n"
        + "a,ppo-s1,3.0,false,false,nominal,false,true\n"
        + "a,ppo-s0,5.0,false,true,delay-1,false,false\n"
    )
    assert table.main([str(path)]) == 0
    out = capsys.readouterr().out
    assert "| nominal | 2.000 (1/1) | 2.000 (1/2) |" in out  # (1 + 3) / 2; one cycling
    assert "| delay-1 | n/a | 5.000 (0/1) |" in out
    (tmp_path / "plain.csv").write_text("case,controller,cost\n")
    assert table.main([str(tmp_path / "plain.csv")]) == 2


def test_plot_curves_skips_a_reference_without_a_design(tmp_path, capsys):
    """Beyond the flutter speed no PID meets the margins: the curve is drawn without it
    (it was a traceback)."""
    curves = _load("plot_curves")
    out = tmp_path / "curves.png"
    run = ROOT / "agents" / "reference" / "ppo-flutter-300k"
    argv = [str(run), "--reference", "pid,lqg", "--episodes", "1", "--out", str(out)]
    assert curves.main(argv) == 0
    captured = capsys.readouterr()
    assert (
        "no pid line at M = 0.66" in captured.err and "lqg: mean validation return" in captured.out
    )
    assert out.is_file()
