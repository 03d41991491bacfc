"""tools/merge_summaries.py: the union of the sweeps' columns, run_dir relative to OUT, a clear error."""
import csv
import os
import sys

import merge_summaries


def write(path, header, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def merge(monkeypatch, *args):
    monkeypatch.setattr(sys, "argv", ["merge_summaries.py", *args])
    return merge_summaries.main()


def test_union_of_columns_and_relative_run_dirs(tmp_path, monkeypatch):
    a, b, out = tmp_path / "a", tmp_path / "b", tmp_path / "out"
    write(str(a / "summary.csv"), ["mu", "eta_r", "run_dir"], [["0.1", "10", "p000"]])
    write(str(b / "summary.csv"), ["mu", "chi", "run_dir"], [["1", "0.7", "p001"], ["1", "0.8", ""]])
    assert merge(monkeypatch, str(out), str(a), str(b)) == 0
    with open(out / "summary.csv") as f:
        rows = list(csv.DictReader(f))
        columns = rows[0].keys()
    assert list(columns) == ["mu", "eta_r", "run_dir", "chi"]
    assert [r["mu"] for r in rows] == ["0.1", "1", "1"]
    assert rows[0]["chi"] == "" and rows[1]["eta_r"] == ""
    assert rows[0]["run_dir"] == os.path.join("..", "a", "p000")
    assert rows[1]["run_dir"] == os.path.join("..", "b", "p001")
    assert rows[2]["run_dir"] == ""  # no run directory: left empty


def test_a_sweep_without_summary_is_an_error(tmp_path, monkeypatch, capsys):
    assert merge(monkeypatch, str(tmp_path / "out"), str(tmp_path / "missing")) == 1
    assert "no summary.csv" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_usage_without_arguments(monkeypatch, capsys):
    assert merge(monkeypatch, str("out")) == 1
    assert "Merge the summary.csv" in capsys.readouterr().err
