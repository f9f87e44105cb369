"""ilgap.solve against `ilgap solve --json` on the same files, and its arrays."""

import json
import math

import numpy as np
import pytest

import ilgap

MEASURES = ("gap", "worst_case_gap", "estimation_error", "objective", "certificate_residual")


@pytest.mark.parametrize(
    "options",
    [
        {},
        {"split": 0.3, "replay": 40, "replay_seed": 3, "second_term": "all", "bc_fallback": 1},
        {"algos": ("mm", "re"), "lp_solver": "staircase-ipm"},
    ],
)
def test_solve_agrees_with_the_cli(cli, tmp_path, options):
    mdp = ilgap.instance("mixture", n=30, horizon=6)
    instance, csv = tmp_path / "mix.json", tmp_path / "d.csv"
    mdp.save(str(instance))
    data = ilgap.sample(mdp, 30, seed=11)
    data.save(str(csv))
    flags = {"split": "--split", "replay": "--replay", "replay_seed": "--replay-seed",
             "second_term": "--re-second-term", "bc_fallback": "--bc-fallback",
             "lp_solver": "--lp-solver"}
    args = ["solve", "-i", instance, "-d", csv, "--json"]
    for key, value in options.items():
        args += ["--algos", ",".join(value)] if key == "algos" else [flags[key], value]
    expected = json.loads(cli(*args).stdout)
    got = ilgap.solve(ilgap.load_instance(str(instance)), ilgap.load_dataset(mdp, str(csv)),
                      **options)
    assert list(got) == list(expected)
    for name, estimate in got.items():
        for measure in MEASURES:
            assert estimate[measure] == expected[name][measure], (name, measure)


def forward(mdp, policy):
    """d_t(s, a) of `policy` by NumPy's own forward pass over the instance's arrays."""
    P = mdp.transitions()
    d = [mdp.initial[:, None] * policy[0]]
    for t in range(mdp.horizon - 1):
        d.append(np.einsum("sa,san->n", d[-1], P[t])[:, None] * policy[t + 1])
    return np.array(d)


def test_policy_and_occupancy_arrays():
    mdp = ilgap.instance("fig3", horizon=5)
    result = ilgap.solve(mdp, ilgap.sample(mdp, 20, seed=4))
    H, S, A = mdp.horizon, mdp.states, mdp.actions
    expert = np.zeros((H, S, A))
    expert[np.arange(H)[:, None], np.arange(S)[None, :], mdp.expert] = 1.0
    value = lambda d: float((d * mdp.rewards).sum())  # noqa: E731
    for name, estimate in result.items():
        for table in ("policy", "occupancy"):
            assert estimate[table].shape == (H, S, A) and estimate[table].dtype == np.float64
        assert np.allclose(estimate["policy"].sum(axis=2), 1.0, atol=1e-9), name
        assert np.allclose(estimate["occupancy"], forward(mdp, estimate["policy"]), atol=1e-12)
        gap = value(forward(mdp, expert)) - value(estimate["occupancy"])
        assert math.isclose(estimate["gap"], gap, abs_tol=1e-9), name
    assert result["bc"]["objective"] is None and result["bc"]["target"] is None
    assert result["mm"]["target"].shape == (H, S, A)


def test_bad_options_raise_the_cli_message(cli, tmp_path):
    mdp = ilgap.instance("fig2", horizon=4)
    instance, csv = tmp_path / "f.json", tmp_path / "d.csv"
    mdp.save(str(instance))
    data = ilgap.sample(mdp, 5)
    data.save(str(csv))
    for option, flag, value in [("split", "--split", 1.5), ("replay", "--replay", 0),
                                ("bc_fallback", "--bc-fallback", 7),
                                ("second_term", "--re-second-term", "d3")]:
        result = cli("solve", "-i", instance, "-d", csv, flag, value, check=False)
        assert result.returncode == 2
        with pytest.raises(ilgap.InputError) as raised:
            ilgap.solve(mdp, data, **{option: value})
        assert result.stderr.strip() == f"ilgap: error: {raised.value}"
    with pytest.raises(ilgap.InputError, match="unknown"):
        ilgap.solve(mdp, data, algos=("gail",))
    with pytest.raises(ilgap.InputError, match="^data: dataset has horizon 6"):
        ilgap.solve(mdp, ilgap.sample(ilgap.instance("fig2", horizon=6), 3))
