"""Sweeps from Python: the same trials.csv as the CLI's, byte for byte, and the
result files as NumPy columns."""

import json
import os
import threading
import time

import numpy as np
import pytest

import ilgap

SMALL = {
    "name": "small",
    "description": "Two tiny grids for the Python tests.",
    "seed": 3,
    "trials": 3,
    "estimators": ["bc", "mm", "re"],
    "options": {"split": 0.5, "replay": "exact", "re_second_term": "d2", "bc_fallback": "uniform"},
    "grids": [
        {"instance": "mm-lower-bound", "horizons": [4, 8], "n": [16, 64]},
        {"instance": "bc-lower-bound", "states": 4, "actions": 2, "horizons": [5], "n": [50]},
    ],
}


def test_quick_preset_equals_the_cli_byte_for_byte(cli, tmp_path):
    cli("sweep", "quick", "--out", tmp_path / "cli", "--threads", 2, "--quiet")
    report = ilgap.sweep("quick", tmp_path / "py", threads=1, progress=False)
    expected = (tmp_path / "cli" / "trials.csv").read_bytes()
    assert (tmp_path / "py" / "trials.csv").read_bytes() == expected
    assert report["trials"] == 60 and report["trials_resumed"] == 0
    trials = ilgap.read_trials(tmp_path / "py")
    assert len(trials["gap"]) == expected.count(b"\n") - 1 == 180


def test_a_dict_config_is_the_cli_json_file(cli, tmp_path):
    config = tmp_path / "small.json"
    config.write_text(json.dumps(SMALL))
    cli("sweep", config, "--out", tmp_path / "cli", "--quiet")
    ilgap.sweep(SMALL, tmp_path / "py", threads=2, progress=False)
    assert (tmp_path / "py" / "trials.csv").read_bytes() == (
        tmp_path / "cli" / "trials.csv"
    ).read_bytes()
    again = ilgap.sweep(SMALL, tmp_path / "py", resume=True, progress=False)
    assert again["trials_resumed"] == again["trials"] == 15
    with pytest.raises(ilgap.InputError, match="resume"):
        ilgap.sweep(SMALL, tmp_path / "py", progress=False)


def test_read_trials_columns(tmp_path):
    ilgap.sweep(SMALL, tmp_path, threads=2, progress=False)
    trials = ilgap.read_trials(tmp_path)
    rows = (tmp_path / "trials.csv").read_text().splitlines()
    header = rows[0].split(",")
    assert list(trials) == header
    assert all(len(column) == len(rows) - 1 for column in trials.values())
    assert trials["instance"].dtype.kind == "U" and trials["estimator"].dtype.kind == "U"
    for name in ("states", "actions", "horizon", "n", "trial"):
        assert trials[name].dtype == np.int64
    for name in ("gap", "worst_case_gap", "estimation_error", "objective", "theory_rate"):
        assert trials[name].dtype == np.float64
    first = rows[1].split(",")
    assert trials["instance"][0] == first[0] and trials["gap"][0] == float(first[7])
    bc = trials["estimator"] == "bc"
    assert np.isnan(trials["objective"][bc]).all() and not np.isnan(trials["objective"][~bc]).any()
    assert set(np.unique(trials["n"])) == {16, 50, 64}


def test_read_summary(tmp_path):
    ilgap.sweep(SMALL, tmp_path, threads=2, progress=False)
    summary = ilgap.read_summary(tmp_path)
    document = json.loads((tmp_path / "summary.json").read_text())
    assert summary["config"]["name"] == "small" and summary["seed"] == 3
    fits = summary["fits"]
    fitted = [fit["fit"] is not None for fit in document["fits"]]
    assert 0 < sum(fitted) < len(fitted)  # the one-cell grid has nothing to fit
    assert fits["fit.alpha"].dtype == np.float64 and len(fits["fit.alpha"]) == len(fitted)
    assert (~np.isnan(fits["fit.alpha"])).tolist() == fitted
    assert [ci is not None for ci in fits["fit.alpha_ci"]] == fitted
    assert fits["estimator"].tolist() == [fit["estimator"] for fit in document["fits"]]
    first = summary["constants"]["cells"][0]
    assert first["n"].tolist() == [cell["n"] for cell in document["constants"][0]["cells"]]
    with pytest.raises(ilgap.InputError, match="cannot open"):
        ilgap.read_summary(tmp_path / "missing")


def test_columns_turns_lists_of_records_into_arrays():
    rows = [{"n": 1, "fit": {"a": 0.5, "ci": [0.4, 0.6]}, "x": []},
            {"n": 2, "fit": {"a": 0.25, "ci": [0.2, 0.3]}, "x": [1]}]
    columns = ilgap._columns({"rows": rows})["rows"]
    assert columns["n"].tolist() == [1, 2] and columns["fit.a"].dtype == np.float64
    assert columns["fit.ci"].shape == (2, 2)
    assert columns["x"] == [[], [1]]  # ragged lists stay lists
    mixed = ilgap._columns([{"a": 1, "s": "x"}, {"b": 2.5}])
    assert np.isnan(mixed["b"][0]) and mixed["b"][1] == 2.5 and mixed["a"][0] == 1
    assert mixed["s"].tolist() == ["x", None]


def test_the_gil_is_released_during_a_sweep(tmp_path):
    ticks = []
    worker = threading.Thread(
        target=ilgap.sweep, args=("quick", tmp_path), kwargs={"threads": 1, "progress": False}
    )
    start = time.monotonic()
    worker.start()
    while worker.is_alive():
        ticks.append(time.monotonic())
        time.sleep(0.001)
    worker.join()
    elapsed = time.monotonic() - start
    # Python kept running beside the sweep (a held GIL would allow one tick at
    # most); the bound is loose because a loaded machine stretches each sleep.
    assert elapsed > 0.1 and len(ticks) >= 10
    assert (tmp_path / "trials.csv").exists()


def test_data_dir_holds_the_presets(monkeypatch, tmp_path):
    assert os.path.isfile(os.path.join(ilgap.data_dir(), "sweeps", "quick.json"))
    monkeypatch.setenv("ILGAP_DATA_DIR", str(tmp_path))
    with pytest.raises(ilgap.InputError, match="^ILGAP_DATA_DIR: .* holds no sweeps/"):
        ilgap.data_dir()
    (tmp_path / "sweeps").mkdir()
    assert ilgap.data_dir() == str(tmp_path)
