"""Command-line help and errors: version, defaults in every --help, valid names listed, the real
Mach limits, rounded numbers (issue 10, item 20)."""

import argparse
import importlib.util
from pathlib import Path

import pytest

import gustenv
from gustenv.benchmark import SUITES
from gustenv.cli import build_parser, main
from gustenv.control import CONTROLLERS
from gustenv.validation import CASES

ROOT = Path(__file__).resolve().parents[1]


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def _shows_every_default(parser: argparse.ArgumentParser) -> None:
    """Every option with a value as default shows it in the help."""
    text = " ".join(parser.format_help().split())
    for action in parser._actions:
        default = action.default
        if not action.option_strings or default in (None, False, argparse.SUPPRESS):
            continue
        assert f"(default: {default})" in text, (parser.prog, action.dest, default)


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"gustenv {gustenv.__version__}"


def test_every_subcommand_shows_its_defaults():
    parser = build_parser()
    subs = _subparsers(parser)
    assert set(subs) == {
        "validate",
        "indicial",
        "simulate",
        "benchmark",
        "leaderboard",
        "resolution",
        "avi",
        "flutter",
        "tradeoff",
    }
    for sub in subs.values():
        assert issubclass(sub.formatter_class, argparse.ArgumentDefaultsHelpFormatter)
        _shows_every_default(sub)
    text = " ".join(subs["indicial"].format_help().split())
    assert "(default: 100)" in text and "(default: 0.005)" in text


def test_indicial_help_gives_the_real_mach_limits():
    text = " ".join(_subparsers(build_parser())["indicial"].format_help().split())
    assert "0 <= M <= 0.99" in text and "M >= 1.01" in text
    assert "M < 1" not in text and "M > 1" not in text


def test_validate_lists_the_cases_in_help_and_error(tmp_path, capsys):
    text = " ".join(_subparsers(build_parser())["validate"].format_help().split())
    for name in CASES:
        assert name in text
    rc = main(["validate", "--no-progress", "--out", str(tmp_path / "v"), "--cases", "nope"])
    assert rc == 2
    err = capsys.readouterr().err
    assert "nope" in err and all(name in err for name in CASES)
    assert not (tmp_path / "v").exists()  # refused before anything is written


def test_benchmark_lists_controllers_and_suites_in_help_and_error(tmp_path, capsys):
    text = " ".join(_subparsers(build_parser())["benchmark"].format_help().split())
    for name in CONTROLLERS:
        assert name in text
    for name in SUITES:
        assert name in text
    rc = main(["benchmark", "--controllers", "zero,nope", "--out", str(tmp_path / "b")])
    assert rc == 2
    err = capsys.readouterr().err
    assert "nope" in err and all(name in err for name in CONTROLLERS)
    with pytest.raises(SystemExit) as exc:
        main(["benchmark", "--suite", "nope", "--out", str(tmp_path / "b")])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert all(name in err for name in SUITES)


def test_numbers_in_errors_are_rounded(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["indicial", "--mach", "0.5", "--dt", "-0.123456789", "--out", str(tmp_path / "x")])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "got -0.1235" in err and "0.123456789" not in err


def test_simulate_airspeed_error_is_rounded(capsys):
    assert main(["simulate", "--mach", "0.5", "--airspeed", "100"]) == 2
    err = capsys.readouterr().err
    # a = 320.529 m/s at 5000 m ISA: mach * a = 160.265 m/s, printed as such (not 160.26469...)
    assert "airspeed = 100 m/s" in err and "= 160.265 m/s" in err
    assert "160.2646" not in err


def test_simulate_action_error_is_rounded(tmp_path):
    from gustenv.envs.config import GustEnvConfig
    from gustenv.envs.simulate import make_gust, simulate

    config = GustEnvConfig()
    gust = make_gust("sharp", config)
    with pytest.raises(ValueError, match=r"got \[3\.333\]"):
        simulate(gust, config, action=3.3333333333)


def _load_script(name: str):
    spec = importlib.util.spec_from_file_location(f"agents_{name}", ROOT / "agents" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize(
    "script, call",
    [
        ("train", lambda m: m.parse_args(["--help"])),
        ("evaluate", lambda m: m.parse_args(["--help"])),
        ("plot_curves", lambda m: m.main(["--help"])),
    ],
)
def test_agent_scripts_show_their_defaults(script, call, capsys):
    pytest.importorskip("yaml")
    module = _load_script(script)
    with pytest.raises(SystemExit) as exc:
        call(module)
    assert exc.value.code == 0
    text = " ".join(capsys.readouterr().out.split())
    defaults = {
        "train": ["(default: 0)", "(default: 10000)", "(default: 12)", "(default: cpu)"],
        "evaluate": ["(default: cs25-1cos)", "(default: zero,pid,feedforward,lqg,mpc,oracle)"],
        "plot_curves": ["(default: learning_curves.png)", "(default: pid,lqg)"],
    }[script]
    for default in defaults:
        assert default in text, (script, default)
    assert "(default: None)" not in text and "(default: False)" not in text
    if script == "evaluate":
        assert all(name in text for name in CONTROLLERS) and all(name in text for name in SUITES)


def test_evaluate_lists_controllers_for_a_wrong_name(capsys):
    pytest.importorskip("yaml")
    module = _load_script("evaluate")
    with pytest.raises(SystemExit) as exc:
        module.parse_args(["run", "--compare", "--controllers", "pid,nope"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "nope" in err and all(name in err for name in CONTROLLERS)
