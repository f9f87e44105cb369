"""Datasets from Python: the CLI's sample stream, and a user's own arrays checked
with the CSV reader's messages."""

import numpy as np
import pytest

import ilgap


@pytest.fixture
def mdp():
    return ilgap.instance("mm-lower-bound", n=100, horizon=6)


def test_sample_is_the_cli_sample_byte_for_byte(cli, mdp, tmp_path):
    instance, out = tmp_path / "mm.json", tmp_path / "d.csv"
    mdp.save(str(instance))
    cli("sample", "-i", instance, "--n", 30, "--seed", 5, "--trial", 2, "-o", out)
    data = ilgap.sample(mdp, 30, seed=5, trial=2)
    assert data.to_csv() == out.read_text()
    assert ilgap.load_dataset(mdp, str(out)) == data
    assert ilgap.sample(mdp, 30, seed=5, trial=3) != data


def test_trajectories_shape_dtype_and_round_trip(mdp):
    data = ilgap.sample(mdp, 12, seed=1)
    steps = data.trajectories
    assert steps.shape == (12, mdp.horizon, 2) and steps.dtype == np.int64
    assert len(data) == data.size == 12 and data.horizon == mdp.horizon
    assert (steps[:, :, 1] == mdp.expert[np.arange(mdp.horizon), steps[:, :, 0]]).all()
    assert ilgap.dataset(mdp, steps) == data
    assert ilgap.dataset(mdp, steps.astype(np.int32)) == data
    assert data.slice(2, 5).trajectories.tolist() == steps[2:5].tolist()


def cli_message(cli, mdp, steps, tmp_path):
    """The CSV reader's message for the same steps (after its file prefix)."""
    instance, csv = tmp_path / "mm.json", tmp_path / "bad.csv"
    mdp.save(str(instance))
    rows = ["trajectory,t,state,action"]
    rows += [f"{i},{t},{s},{a}" for i, row in enumerate(steps) for t, (s, a) in enumerate(row)]
    csv.write_text("\n".join(rows) + "\n")
    result = cli("solve", "-i", instance, "-d", csv, check=False)
    assert result.returncode == 2
    prefix = f"ilgap: error: {csv}: "
    assert result.stderr.startswith(prefix)
    return result.stderr.strip()[len(prefix):]


@pytest.mark.parametrize(
    "edit",
    [
        lambda steps: steps.__setitem__((1, 3, 0), 7),  # state out of range
        lambda steps: steps.__setitem__((0, 2, 1), 1),  # not the expert's action
        lambda steps: steps.__setitem__((2, 0, 1), 5),  # action out of range
        lambda steps: steps.__setitem__((3, 0, 0), 1) or steps.__setitem__((3, 1, 0), 0),
    ],
)
def test_bad_arrays_raise_the_csv_readers_message(cli, mdp, tmp_path, edit):
    steps = ilgap.sample(mdp, 4, seed=2).trajectories.copy()
    edit(steps)
    with pytest.raises(ilgap.InputError) as raised:
        ilgap.dataset(mdp, steps)
    message = str(raised.value)
    assert message.startswith("trajectories: trajectory ")
    assert message == "trajectories: " + cli_message(cli, mdp, steps, tmp_path)


def test_bad_shapes_and_types_name_the_field(mdp):
    steps = ilgap.sample(mdp, 3, seed=0).trajectories
    with pytest.raises(ilgap.InputError, match=r"^trajectories: shape \(3, 6\) is not \(N, 6, 2\)"):
        ilgap.dataset(mdp, steps[:, :, 0])
    with pytest.raises(ilgap.InputError, match=r"^trajectories: shape \(3, 5, 2\)"):
        ilgap.dataset(mdp, steps[:, :5, :])
    with pytest.raises(ilgap.InputError, match="^trajectories: dtype float64 is not an integer"):
        ilgap.dataset(mdp, steps.astype(float))
    with pytest.raises(ilgap.InputError, match="^trajectories: dataset has no trajectories"):
        ilgap.dataset(mdp, np.zeros((0, 6, 2), dtype=np.int64))
    with pytest.raises(ilgap.InputError, match="out of range"):
        ilgap.dataset(mdp, np.full((1, 6, 2), 2**40, dtype=np.int64))
    negative = steps.copy()
    negative[1, 4, 0] = -1  # a CSV reader stops at the "-"; an array gets the range check
    with pytest.raises(ilgap.InputError,
                       match=r"^trajectories: trajectory 1, t 4: state -1 out of range \[0, 2\)"):
        ilgap.dataset(mdp, negative)
    with pytest.raises(ilgap.InputError, match="^n: 0 must be positive"):
        ilgap.sample(mdp, 0)
