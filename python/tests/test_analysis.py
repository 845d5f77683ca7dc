"""`segment`, `eer` and `fit` against the CLI on the same input files, and their input checks."""

import math
import subprocess

import pyarrow as pa
import pyarrow.csv as pacsv
import pytest

import mothnav
from conftest import INSIDE_PLUME as SHORT
from conftest import read_cli_csv


@pytest.fixture(scope="module")
def sim(cli, tmp_path_factory):
    """A CLI simulation: (directory, scenario file)."""
    d = tmp_path_factory.mktemp("sim")
    cfg = d / "short.toml"
    cfg.write_text(SHORT)
    subprocess.run(
        [str(cli), "simulate", "--config", str(cfg), "--condition", "disturbed", "--flights", "3",
         "--seed", "2", "--out", str(d / "out")],
        check=True, capture_output=True,
    )
    return d / "out", cfg


def cli_csv(cli, out, name, *args):
    subprocess.run([str(cli), *args, "--out", str(out)], check=True, capture_output=True)
    return read_cli_csv(out / name)


def assert_tables_close(a: pa.Table, b: pa.Table):
    assert a.column_names == b.column_names and a.num_rows == b.num_rows > 0
    for name in a.column_names:
        for x, y in zip(a[name].to_pylist(), b[name].to_pylist()):
            if isinstance(x, float) and isinstance(y, float):
                assert x == y or (math.isnan(x) and math.isnan(y)), name
            else:
                assert x == y, name


@pytest.mark.parametrize("solver,select", [("exact", "hmm"), ("exact", "penalty"), ("online", "hmm")])
def test_segment_matches_the_cli(cli, sim, tmp_path, solver, select):
    out, _ = sim
    tracks = out / "tracks.csv"
    expected = cli_csv(cli, tmp_path / "seg", "labels.csv", "segment", str(tracks),
                       "--solver", solver, "--select", select)
    labels, summary = mothnav.segment(tracks, solver=solver, select=select)
    assert_tables_close(labels, expected)
    assert len(summary["flights"]) == 3


def test_segment_of_a_table_labels_every_sample():
    tracks, _ = mothnav.simulate(mothnav.Scenario.from_toml(SHORT), "undisturbed", 2, 3)
    labels, _ = mothnav.segment(tracks)
    assert labels.num_rows == tracks.num_rows
    assert set(labels["phase"].to_pylist()) <= {"explore", "exploit"}
    via_pandas, _ = mothnav.segment(tracks.to_pandas())
    assert via_pandas.equals(labels)


def test_eer_matches_the_cli(cli, sim, tmp_path):
    out, _ = sim
    tracks = out / "tracks.csv"
    expected = cli_csv(cli, tmp_path / "eer", "eer.csv", "eer", str(tracks), "--condition", "disturbed")
    curve, flights = mothnav.eer(None, tracks, condition="disturbed")
    assert_tables_close(curve, expected)
    assert flights.num_rows == 3
    # With a separate labels table, as from `segment`.
    labels, _ = mothnav.segment(tracks)
    labels_file = tmp_path / "labels.csv"
    pacsv.write_csv(labels, labels_file, pacsv.WriteOptions(quoting_style="none"))
    expected = cli_csv(cli, tmp_path / "eer2", "eer.csv", "eer", str(labels_file), str(tracks),
                       "--condition", "disturbed")
    curve, _ = mothnav.eer(labels, tracks, condition="disturbed")
    assert_tables_close(curve, expected)


def test_fit_matches_the_cli(cli, sim, tmp_path):
    _, cfg = sim
    measured = tmp_path / "m.csv"
    rows = ["flight,t,x,y,z,condition"]
    for f, cond in (("a", "undisturbed"), ("b", "disturbed")):
        for i in range(100):
            t = i * 0.02
            rows.append(f"{f},{t},{2.0 - 0.3 * t},{0.05 * math.sin(3.0 * t)},{0.01 * t},{cond}")
    measured.write_text("\n".join(rows) + "\n")
    expected = cli_csv(cli, tmp_path / "fit", "fit.csv", "fit", str(measured), "--runs", "2",
                       "--seed", "4", "--config", str(cfg))
    tables = mothnav.fit(measured, runs=2, seed=4, scenario=mothnav.Scenario.load(cfg))
    assert set(tables) == {"fit", "table1", "table2", "anderson_darling", "pca"}
    assert_tables_close(tables["fit"], expected)


def test_bad_tracks_raise_value_error_naming_line_and_column(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("flight,t,x,y,z\na,0.0,1,0,0\na,0.0,1,0,0\n")
    with pytest.raises(ValueError, match=r"bad\.csv:3: column `t`"):
        mothnav.segment(bad)
    with pytest.raises(ValueError, match="column"):
        mothnav.segment(pa.table({"flight": [1, 1], "t": [0.0, 0.1], "x": [0.0, 0.0]}))
    with pytest.raises(ValueError, match="solver"):
        mothnav.segment(bad, solver="magic")
    with pytest.raises(ValueError, match="step"):
        mothnav.eer(None, bad, step=-1.0)
    good, _ = mothnav.simulate(mothnav.Scenario.from_toml(SHORT), "undisturbed", 1, 1)
    with pytest.raises(ValueError, match=r"fit\.runs = 0 is out of range: allowed 1 \.\.= "):
        mothnav.fit(good.drop_columns(["phase"]), runs=0)
    with pytest.raises(FileNotFoundError):
        mothnav.segment(tmp_path / "missing.csv")
