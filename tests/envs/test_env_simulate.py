"""simulate(): CSV and PNG of an open-loop run; the ``simulate`` sub-command."""

import argparse

import numpy as np
import pytest

from gustenv.envs import GustEnvConfig
from gustenv.envs.simulate import CLI_GUSTS, add_simulate_parser, make_gust, simulate
from gustenv.gusts import SharpEdgedGust

CFG = GustEnvConfig(n_panels=16, dt=0.0625, episode_steps=30)


def test_simulate_writes_csv_and_png(tmp_path):
    csv, png = tmp_path / "run.csv", tmp_path / "run.png"
    result = simulate(
        SharpEdgedGust(5.0, onset=CFG.gust_onset), CFG, action=None, out_csv=csv, out_png=png
    )
    header = csv.read_text().splitlines()[0]
    assert header == "t_s,s_chords,gust_mps,cl,cm,hinge,action_0"
    table = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert table.shape == (30, 7)
    np.testing.assert_allclose(table[:, 3], result.cl, rtol=1e-8)
    np.testing.assert_allclose(table[:, 1], table[:, 0] / CFG.flight.seconds_per_chord, rtol=1e-8)
    assert np.all(table[:, 6] == 0.0)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_simulate_constant_action_two_surfaces(tmp_path):
    cfg = GustEnvConfig(n_panels=16, dt=0.0625, episode_steps=10, actuator="flap+pitch")
    result = simulate(SharpEdgedGust(0.0), cfg, action=[0.5, -0.25], out_csv=tmp_path / "a.csv")
    assert (
        (tmp_path / "a.csv")
        .read_text()
        .startswith("t_s,s_chords,gust_mps,cl,cm,hinge,action_0,action_1\n")
    )
    assert result.actions.shape == (2, 10) and result.positions.shape == (2, 10)
    with pytest.raises(ValueError, match="action must be finite and in"):
        simulate(SharpEdgedGust(0.0), cfg, action=[2.0, 0.0])
    with pytest.raises(ValueError, match="action must have 2 entries"):
        simulate(SharpEdgedGust(0.0), cfg, action=[0.1, 0.2, 0.3])


@pytest.mark.parametrize("kind", CLI_GUSTS)
def test_cli_sub_command(tmp_path, kind, capsys):
    parser = argparse.ArgumentParser(prog="gustenv")
    sub = parser.add_subparsers(dest="command", required=True)
    add_simulate_parser(sub)
    out = tmp_path / f"{kind}.csv"
    args = parser.parse_args(
        [
            "simulate",
            "--gust",
            kind,
            "--duration",
            "0.02",
            "--out",
            str(out),
            "--actuator",
            "camber",
            "--action",
            "0.1",
        ]
        + (["--plot", str(tmp_path / "p.png")] if kind == "1cos" else [])
    )
    assert args.func(args) == 0
    assert out.exists() and "wrote" in capsys.readouterr().out
    table = np.loadtxt(out, delimiter=",", skiprows=1)
    assert np.all(np.isfinite(table)) and np.all(table[:, 6] == 0.1)


def test_make_gust_rejects_unknown_kind():
    with pytest.raises(ValueError, match="gust kind must be one of"):
        make_gust("tornado", CFG)
