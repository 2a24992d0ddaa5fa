import csv

import numpy as np

from gustenv.cli import main


def test_indicial_writes_csv_and_plot(tmp_path):
    out, png = tmp_path / "ind.csv", tmp_path / "ind.png"
    rc = main(
        [
            "indicial",
            "--mach",
            "2.0",
            "--input",
            "gust",
            "--panels",
            "40",
            "--dt",
            "0.02",
            "--chords",
            "3",
            "--out",
            str(out),
            "--plot",
            str(png),
        ]
    )
    assert rc == 0
    rows = list(csv.reader(open(out)))
    assert rows[0] == ["s_chords", "cl", "cm_le", "cm_c4"]
    data = np.array(rows[1:], dtype=float)
    assert data.shape == (150, 4)
    assert data[-1, 1] == np.float64(data[-1, 1]) and abs(data[-1, 1] - 4 / np.sqrt(3)) < 0.01
    assert png.stat().st_size > 1000


def test_indicial_extrapolate(tmp_path):
    out = tmp_path / "ext.csv"
    assert (
        main(
            [
                "indicial",
                "--mach",
                "0.5",
                "--panels",
                "50",
                "--dt",
                "0.01",
                "--chords",
                "0.3",
                "--extrapolate",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert len(open(out).readlines()) == 31


def test_indicial_rejects_sonic_mach(tmp_path, capsys):
    rc = main(["indicial", "--mach", "1.0", "--out", str(tmp_path / "x.csv")])
    assert rc == 2
    assert "mach" in capsys.readouterr().err


def test_validate_quick_subset(tmp_path):
    rc = main(
        [
            "validate",
            "--quick",
            "--no-progress",
            "--out",
            str(tmp_path),
            "--cases",
            "fig10_supersonic_map",
        ]
    )
    assert rc == 0
    assert (tmp_path / "summary.csv").exists()
