"""CLI smoke tests: ``instab chart --quick`` writes its files, ``instab modes`` prints, bad input exits 2."""

import numpy as np
import pytest

import instab
from instab.cli.main import main
from instab.io.csvfile import read_csv


def test_chart_quick_writes_files(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["chart", "gyro3", "--quick", "--out", str(out), "--no-progress"]) == 0
    text = capsys.readouterr().out
    for name in ("chart.png", "chart.csv", "tongues.csv", "chart.nc"):
        assert (out / name).stat().st_size > 0
        assert str(out / name) in text
    assert "w1+w2, L=1" in text  # one of the strongest unstable intervals, on the console
    unstable = read_csv(out / "chart.csv")["unstable"]
    log = (out / "chart.log").read_text()
    extra = int(log.split("omega_m points: 80 uniform + ")[1].split()[0]) if "80 uniform + " in log else 0
    assert len(unstable) == (80 + extra) * 12 and extra % 5 == 0  # --quick: 80 x 12, plus 5 per narrow tongue
    assert any(unstable == 1) and any(unstable == 0)


def test_chart_harmonics_option(tmp_path, capsys):
    assert main(["chart", "mathieu", "--quick", "--out", str(tmp_path), "--no-progress",
                 "--omega-min", "1.5", "--omega-max", "2.5", "--harmonics", "1"]) == 0
    assert "2w1, L=1" in capsys.readouterr().out


def test_modes_prints_the_table(capsys):
    assert main(["modes", "gyro3"]) == 0
    text = capsys.readouterr().out
    md = instab.modes(instab.random_gyroscopic_system(3, n_harmonics=2, seed=3))
    for w in md.omega:
        assert f"{w:.8g}" in text


@pytest.mark.parametrize("argv, name", [
    (["chart", "gyro3", "--quick", "--eps-max", "-1"], "--eps-max"),
    (["chart", "gyro3", "--quick", "--omega-min", "5", "--omega-max", "2"], "--omega-max"),
    (["chart", "gyro3", "--harmonics", "3"], "--harmonics"),
    (["chart", "no-such-model"], "no-such-model"),
    (["modes", "missing.toml"], "missing.toml"),
])
def test_bad_input_exits_2_naming_it(argv, name, capsys):
    assert main(argv) == 2
    assert name in capsys.readouterr().err


def test_bad_type_exits_2_naming_the_flag(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["chart", "--n-omega", "many"])
    assert exc.value.code == 2
    assert "--n-omega" in capsys.readouterr().err


def test_chart_png_is_an_image(tmp_path):
    pytest.importorskip("matplotlib")
    import matplotlib.image

    main(["chart", "gyro3", "--quick", "--out", str(tmp_path), "--no-progress"])
    img = matplotlib.image.imread(tmp_path / "chart.png")
    assert img.ndim == 3 and img.shape[0] > 300 and np.ptp(img[..., :3]) > 0.5


def test_chart_with_worker_processes_matches_serial(tmp_path):
    from instab.chart import read_chart_csv

    main(["chart", "gyro3", "--quick", "--out", str(tmp_path / "a"), "--no-progress", "--workers", "1"])
    main(["chart", "gyro3", "--quick", "--out", str(tmp_path / "b"), "--no-progress", "--workers", "2"])
    a, b = read_chart_csv(tmp_path / "a" / "chart.csv"), read_chart_csv(tmp_path / "b" / "chart.csv")
    for key in ("growth_rate", "spectral_radius", "unstable"):
        np.testing.assert_array_equal(a[key], b[key])
    assert list(a["label"]) == list(b["label"])
    # the pooled run draws its figure in a worker while it writes the tables: the same image
    assert (tmp_path / "a" / "chart.png").read_bytes() == (tmp_path / "b" / "chart.png").read_bytes()
