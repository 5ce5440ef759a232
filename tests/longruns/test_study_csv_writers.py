"""Study CSVs go through the self-describing writer (instab.io.csvfile.write_csv, or a result's own to_csv built on
it): units in the column names, a header with the model and the method. Read statically, nothing is run.

``RAW_WRITERS`` lists the studies that still write CSV rows with ``csv.writer`` (no units, no header). The list
may only shrink: a new study with a raw writer fails, and so does an entry whose study no longer has one (delete
it). The converted studies' files are read back in their own tests (e.g. tests/gears_lumped/test_response_studies.py).
"""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
STUDIES = ROOT / "studies"

RAW_WRITERS = {
    "eritenel_parker_fig6.py", "eritenel_parker_speed_loci.py", "eritenel_parker_table1.py", "geared_rotor_floquet.py",
    "geared_rotor_modes.py", "helical_3d_instability.py", "wang_parker_2021_fig3.py", "wang_parker_2021_fig4.py",
    "wang_parker_2021_fig6.py", "wang_parker_2021_fig7.py", "wang_parker_2021_speed_diagram.py",
    "wang_parker_2021_table2.py",
}


def _raw() -> set:
    return {p.name for p in STUDIES.glob("*.py") if "csv.writer" in p.read_text(encoding="utf-8")}


def test_no_new_study_writes_raw_csv():
    new = sorted(_raw() - RAW_WRITERS)
    assert not new, f"studies writing CSV without units or header (use instab.io.csvfile.write_csv): {new}"


def test_raw_writer_list_is_current():
    converted = sorted(RAW_WRITERS - _raw())
    assert not converted, f"these studies no longer use csv.writer; remove them from RAW_WRITERS: {converted}"


def test_converted_studies_use_the_writer():
    for name in ("zhang_2016_mode_families.py", "zhang_2016_coupling_stiffness.py", "xiao_2016_modes.py",
                 "xiao_2016_response.py"):
        assert "write_csv(" in (STUDIES / name).read_text(encoding="utf-8"), name
