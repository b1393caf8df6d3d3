"""The sweep's statistics and its directory: Wilson's lower bound, failure classes, the
resume of an interrupted sweep (without Ray: the engine is replaced by a recorder)."""

from __future__ import annotations

import json

import pytest

from locoman.errors import InvalidInput
from locoman.sweep import engine, run
from locoman.sweep.engine import Cluster
from locoman.sweep.store import Store
from locoman.sweep.summary import Z_95, reason_class, wilson_lower
from locoman.sweep.worker import row


def test_wilson_lower_bound_matches_its_closed_forms():
    assert wilson_lower(0, 0) == 0.0
    assert wilson_lower(0, 40) == 0.0
    for n in (10, 40, 200):  # all successes: n / (n + z^2)
        assert wilson_lower(n, n) == pytest.approx(n / (n + Z_95**2))
    # one failure in 40: below the observed 97.5 %, above the normal approximation's 92.7 %
    assert 0.85 < wilson_lower(39, 40) < 0.975


def test_failures_with_different_numbers_are_one_class():
    a = reason_class("the robot fell at t = 3.40 s: ZMP 6.5 cm outside the support polygon")
    b = reason_class("the robot fell at t = 8.71 s: ZMP 0.2 cm outside the support polygon")
    assert a == b and "#" in a


def _fake_engine(monkeypatch, sent):
    monkeypatch.setattr(engine, "connect", lambda address, cpus=None: Cluster(None, 1, 2))
    monkeypatch.setattr(engine, "disconnect", lambda: None)

    def execute(scenario, tasks, options, *, slots, timeout, done):
        for index, config in tasks:
            sent.append(index)
            done(row(index, config, "success" if index % 2 else "failure", "missed", 1.0))

    monkeypatch.setattr(engine, "execute", execute)


def test_a_sweep_resumes_where_it_stopped_and_refuses_another_sweep_in_its_directory(
    tmp_path, monkeypatch
):
    sent: list[int] = []
    _fake_engine(monkeypatch, sent)
    spec = run.Sweep("ball", 3, seed=5)
    run.sweep(spec, out=tmp_path, progress=False)
    assert sent == [0, 1, 2]
    lines = (tmp_path / "runs.jsonl").read_text().splitlines()
    (tmp_path / "runs.jsonl").write_text(lines[0] + "\n" + lines[1][:20])  # cut while writing
    sent.clear()
    summary = run.sweep(run.Sweep("ball", 5, seed=5), out=tmp_path, progress=False)
    assert sent == [1, 2, 3, 4]  # the cut line runs again, the kept one does not
    assert summary["runs"] == 5 and summary["succeeded"] == 2 and summary["failed"] == 3
    assert summary["failures_by_reason"] == {"missed": 3}
    rows = [json.loads(line) for line in (tmp_path / "runs.jsonl").read_text().splitlines()]
    assert sorted(r["index"] for r in rows) == [0, 1, 2, 3, 4]
    assert (tmp_path / "summary.png").stat().st_size > 0
    assert "| 5 | 2 | 40.0 % |" in (tmp_path / "summary.md").read_text()
    with pytest.raises(InvalidInput, match=r"holds another sweep \(its seed differ\)"):
        run.sweep(run.Sweep("ball", 5, seed=6), out=tmp_path, progress=False)
    with pytest.raises(InvalidInput, match="is a file"):
        Store(tmp_path / "runs.jsonl", {})


def test_bad_input_is_one_line_and_exit_2_before_any_ray(tmp_path, capsys):
    from locoman.cli import main

    a_file = tmp_path / "f"
    a_file.write_text("")
    cases = [
        (["sweep", "ball", "--runs", "2", "--out", str(a_file)], "is a file"),
        (["sweep", "ball", "--runs", "0"], "--runs: 0 is not in [1, 100000]"),
        (["sweep", "ball", "--runs", "2", "--timeout-per-run", "0"], "must be > 0 s"),
        (["sweep", "kite", "--runs", "2"], "invalid choice: 'kite'"),
        (["sweep", "ball", "--runs", "2", "--robot", "kite"], "kite"),
    ]
    for argv, words in cases:
        try:
            code = main(argv)
        except SystemExit as e:  # argparse's errors exit
            code = e.code
        assert code == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and words in err[0], err
