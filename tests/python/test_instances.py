"""Instances from Python: the CLI's builders and files, their tables as NumPy."""

import json

import numpy as np
import pytest

import ilgap


def test_instance_equals_the_cli_file(cli, tmp_path):
    path = tmp_path / "re.json"
    cli("instance", "re-lower-bound", "--n", 50, "-H", 6, "--states", 5, "-o", path)
    built = ilgap.instance("re-lower-bound", n=50, horizon=6, states=5)
    assert json.loads(built.to_json()) == json.loads(path.read_text())
    loaded = ilgap.load_instance(str(path))
    for field in ("initial", "rewards", "expert"):
        assert np.array_equal(getattr(loaded, field), getattr(built, field))
    assert np.array_equal(loaded.transitions(), built.transitions())


def test_save_round_trips_through_the_cli_reader(cli, tmp_path):
    path = tmp_path / "random.json"
    built = ilgap.instance("random", horizon=4, states=5, actions=3, seed=9, successors=2)
    built.save(str(path))
    data = tmp_path / "d.csv"
    cli("sample", "-i", path, "--n", 3, "-o", data)  # the CLI accepts the file
    assert ilgap.load_instance(str(path)).to_json() == built.to_json()


def test_tables_have_the_documented_shapes_and_dtypes():
    mdp = ilgap.instance("bc-lower-bound", n=40, horizon=5)
    H, S, A = mdp.horizon, mdp.states, mdp.actions
    assert (H, S, A) == (5, 6, 2)
    assert mdp.initial.shape == (S,) and mdp.initial.dtype == np.float64
    assert mdp.initial.sum() == pytest.approx(1.0, abs=1e-12)
    transitions = mdp.transitions()
    assert transitions.shape == (H - 1, S, A, S) and transitions.dtype == np.float64
    assert np.allclose(transitions.sum(axis=3), 1.0, atol=1e-12)
    assert mdp.rewards.shape == (H, S, A) and mdp.rewards.dtype == np.float64
    assert ((mdp.rewards >= 0) & (mdp.rewards <= 1)).all()
    assert mdp.expert.shape == (H, S) and mdp.expert.dtype == np.int64
    assert ((mdp.expert >= 0) & (mdp.expert < A)).all()
    assert mdp.parameters["n"] == 40


def test_csr_transitions_are_the_dense_ones():
    mdp = ilgap.instance("random", horizon=3, states=4, actions=2, seed=1, successors=2)
    dense = mdp.transitions()
    for t in range(mdp.horizon - 1):
        (data, indices, indptr), shape = mdp.transitions_csr(t)
        assert shape == (mdp.states * mdp.actions, mdp.states)
        assert indptr.dtype == np.int64 and len(indptr) == shape[0] + 1
        rebuilt = np.zeros(shape)
        for row in range(shape[0]):
            for k in range(indptr[row], indptr[row + 1]):
                rebuilt[row, indices[k]] += data[k]
        assert np.array_equal(rebuilt, dense[t].reshape(shape))
        assert (np.diff(indptr) == 2).all()  # two successors per (s, a)
    with pytest.raises(ilgap.InputError, match="t: 2 out of range"):
        mdp.transitions_csr(2)


def test_bad_parameters_raise_the_cli_message(cli):
    result = cli("instance", "mm-lower-bound", "-H", 2, "-o", "/dev/null", check=False)
    assert result.returncode == 2
    with pytest.raises(ilgap.InputError) as raised:
        ilgap.instance("mm-lower-bound", horizon=2)
    assert result.stderr.strip() == f"ilgap: error: {raised.value}"
    with pytest.raises(ilgap.InputError, match="unknown"):
        ilgap.instance("no-such-instance")
    with pytest.raises(ilgap.InputError, match="cannot open"):
        ilgap.load_instance("/nonexistent/instance.json")
