"""Study files: every key checked before anything runs; the expansion of grid, zip and
random tables."""
from __future__ import annotations

import pytest

from orchestration.cli import main as cli
from orchestration.sweep import cases as C
from orchestration.sweep import study as S

from .conftest import write_study


@pytest.mark.parametrize("body, words", [
    ('stop_tme = 1.0\n[grid]\n"Controller.K_p" = [1]\n', ["stop_tme", "unknown key"]),
    ('[grid]\n"Controller.K_q" = [1, 2]\n', ["Controller.K_q", "no parameter"]),
    ('[grid]\n"Controler.K_p" = [1, 2]\n', ["Controler.K_p", "unknown component"]),
    ('[grid]\n"Controller.K_p" = ["fast", 2]\n', ["Controller.K_p", "wrong type"]),
    ('[grid]\n"Controller.K_p" = [-5.0]\n', ["Controller.K_p", "-5.0"]),
    ('[grid]\n"Controller.K_p" = []\n', ["Controller.K_p", "empty list"]),
    ('[grid]\n"Controller.K_p" = 5\n', ["Controller.K_p", "list"]),
    ('[random]\nn = 4\n"Process.k_e" = {dist = "uniform", low = 1e4}\n',
     ["Process.k_e", "uniform", "high"]),
    ('[random]\nn = 4\n"Process.k_e" = {dist = "normal"}\n', ["Process.k_e", "mean, std"]),
    ('[random]\nn = 4\n"Process.k_e" = {dist = "gamma", k = 1}\n', ["Process.k_e", "gamma"]),
    ('[random]\nn = 0\n"Process.k_e" = {dist = "uniform", low = 1e4, high = 2e4}\n',
     ["n = 0", ">= 1"]),
    ('[random]\nn = 2.5\n"Process.k_e" = {dist = "uniform", low = 1e4, high = 2e4}\n',
     ["n = 2.5"]),
    ('[zip]\n"Process.L" = [0.85, 0.86]\n"Controller.L" = [0.85]\n', ["[zip]", "equal"]),
    ('[grid]\n"Controller.K_p" = [1]\n[zip]\n"Controller.K_p" = [2]\n', ["Controller.K_p", "both"]),
    ('stop_time = 0.0\n[grid]\n"Controller.K_p" = [1]\n', ["stop_time", "> 0"]),
    ('figures = ["rms_nothing"]\n[grid]\n"Controller.K_p" = [1]\n', ["rms_nothing"]),
    ('', ["nothing varies"]),
])
def test_bad_study_is_refused_naming_the_key(tmp_path, base, capsys, body, words):
    p = write_study(tmp_path, body)
    out = tmp_path / "out"
    rc = cli.main(["sweep", str(p), "--out", str(out), "--dist", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 2, err
    assert err.startswith("deburr: error: ") and err.count("\n") == 1, err
    for w in words:
        assert w in err, (w, err)
    assert not out.exists()          # nothing started


def test_grid_zip_random_expansion(tmp_path, base):
    p = write_study(tmp_path, '[grid]\n"Controller.K_p" = [100, 200, 400]\n'
                              '[zip]\n"Process.L" = [0.849, 0.851]\n"Controller.L" = [0.849, 0.851]\n'
                              '[random]\nn = 5\nseed = 3\n'
                              '"Process.k_e" = {dist = "uniform", low = 1.5e4, high = 2.5e4}\n'
                              '"Process.b3" = {dist = "normal", mean = 0.1, std = 0.01}\n'
                              '"Controller.fast_enabled" = {dist = "choice", values = [0, 1]}\n')
    st = S.load(p)
    combos = C.combinations(st)
    assert len(combos) == 3 * 2 * 5
    assert all(c["Process.L"] == c["Controller.L"] for c in combos)
    draws = [(c["Process.k_e"], c["Process.b3"]) for c in combos if c["Controller.K_p"] == 100]
    assert draws[:5] == draws[5:]                   # every grid point sees the same draws
    assert all(1.5e4 <= k < 2.5e4 for k, _ in draws)
    assert C.combinations(S.load(p)) == combos      # the seed makes it reproducible
    cases = C.expand(st, "0" * 64)
    assert len({c.id for c in cases}) == len(cases)
    c0 = cases[0]
    assert c0.scenario.parameters["Controller"]["K_p"] == 100
    assert c0.scenario.parameters["Process"]["L"] == 0.849
    # the id is the settings' and the system's: another system file, other ids
    assert C.expand(st, "1" * 64)[0].id != c0.id
    assert C.expand(st, "0" * 64)[0].id == c0.id
