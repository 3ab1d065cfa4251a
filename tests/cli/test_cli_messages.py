"""What the commands say: validate names the files it checked, --log-level shows the FMUs'
own messages, a list of problems is a header and a line each."""
from __future__ import annotations

from orchestration.cli.main import main
from orchestration.ssp.cell import PAPER_SCENARIO
from orchestration.validate.command import built_files


def _run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return code, out, err


def test_validate_names_the_files_it_checked(dist_system, capsys):
    code, out, err = _run(capsys, "validate", "--dist", dist_system)
    files = built_files(dist_system)
    assert len(files) >= 6
    lines = out.splitlines()
    assert code == 0, out
    assert lines[:len(files)] == [f"checked {f}" for f in files]
    assert lines[-1] == f"0 problems found in {len(files)} file(s)"


def test_log_level_shows_the_fmus_messages(tmp_path, dist_system, capsys):
    """An unstable gain: the plant logs its failure (fmi2Error) and the exception under it
    (an fmi2OK line); --log-level error shows the first, info both, none by default."""
    text = PAPER_SCENARIO.read_text().split("# Acceptance criteria")[0]
    sc = tmp_path / "s.toml"
    sc.write_text(text)
    args = ("simulate", sc, "--dist", dist_system, "--out", tmp_path / "o", "--quiet",
            "--stop-time", "0.2", "--set", "Controller.K_r=2000")
    code, _, err = _run(capsys, *args)
    assert code == 4 and "deburr: fmu:" not in err
    code, _, err = _run(capsys, *args, "--log-level", "error")
    fmu = [x for x in err.splitlines() if x.startswith("deburr: fmu: ")]
    assert code == 4 and fmu and all(x.startswith("deburr: fmu: Plant: error: Plant 'Plant' "
                                                  "failed at t = ") for x in fmu), fmu
    code, _, err = _run(capsys, *args, "--log-level", "info")
    assert len([x for x in err.splitlines() if x.startswith("deburr: fmu: ")]) >= len(fmu)


def test_two_failed_variants_are_a_header_and_a_line_each(tmp_path, dist_system, capsys):
    text = PAPER_SCENARIO.read_text().split("# Acceptance criteria")[0]
    sc = tmp_path / "s.toml"
    sc.write_text(text + '[ablations.a]\n"Controller.K_r" = 2000.0\n'
                  '[ablations.b]\n"Controller.K_r" = 3000.0\n')
    code, _, err = _run(capsys, "simulate", sc, "--dist", dist_system, "--out", tmp_path / "o",
                        "--quiet", "--stop-time", "0.1")
    lines = err.splitlines()
    i = lines.index("deburr: error: 2 of 3 variants failed:")
    assert code == 4
    assert lines[i + 1].startswith("  [ablations.a] Plant failed in doStep at t = ")
    assert lines[i + 2].startswith("  [ablations.b] Plant failed in doStep at t = ")
    assert len(lines) == i + 3
