"""``instab phasing MODEL``: the tooth-number check of an elastic-ring model (Wang & Parker 2021 Case II)."""

from instab.cli.main import main


def test_case_II_model_lists_the_paper_single_mode_tongue(capsys):
    assert main(["phasing", "wang_parker_2021_case_II", "--harmonics", "2", "--window", "2.2", "2.8",
                 "--modes", "w29", "w30", "w31", "w32", "w33"]) == 0
    out = capsys.readouterr().out
    assert "N=5, Z_s=29, Z_r=101: sequentially phased" in out
    tongues = [line.split()[0] for line in out.splitlines() if line.startswith(("w", "2w"))]
    # Sec. 3.3: Case II at L = 2 has the single-mode tongue of the type-1 mode w29, and no w29+w30 / w31+w32
    assert "2w29," in tongues
    assert "w29+w30," not in tongues and "w31+w32," not in tongues


def test_model_or_tooth_numbers_required(capsys):
    assert main(["phasing"]) == 2
    assert "--planets, --sun, --ring required" in capsys.readouterr().err
