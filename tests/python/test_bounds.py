"""ilgap.bounds against `ilgap bounds ... --json`."""

import json
import math

import numpy as np
import pytest

import ilgap


def cli_json(cli, *args):
    return json.loads(cli("bounds", *args, "--json").stdout)


def test_rates(cli):
    expected = cli_json(cli, "rates", "-S", 6, "-H", 20, "--n", 400, "--delta", 0.1)
    got = ilgap.bounds.rates(6, 20, 400, delta=0.1)
    for name, rate in expected["rates"].items():
        assert got[name] == rate
    assert got["re_tabular_bound"] == expected["re_tabular_bound"]
    assert ilgap.bounds.rate("mm", 2, 16, 100) == pytest.approx(16 * math.sqrt(2 / 100))


def test_lemma7(cli):
    expected = cli_json(cli, "lemma7", "--n", 100)
    got = ilgap.bounds.lemma7(100)
    for event, value in expected["events"].items():
        assert got[event] == value["exact"]
    assert got["e2_max_count"] == 10 and got["e3_max_count"] == expected["e3_max_count"]
    with pytest.raises(ilgap.InputError):
        ilgap.bounds.lemma7(0)


def test_missing_mass(cli, tmp_path):
    mdp = ilgap.instance("bc-lower-bound", n=50, horizon=4)
    path = tmp_path / "bc.json"
    mdp.save(str(path))
    expected = cli_json(cli, "missing-mass", "-i", path, "--n", 25)
    got = ilgap.bounds.missing_mass(mdp, 25)
    assert got["expected"].shape == (4,)
    assert got["expected"].tolist() == [s["expected_missing_mass"] for s in expected["per_step"]]
    assert got["support"].tolist() == [s["support"] for s in expected["per_step"]]
    assert got["total"] == expected["total"] and got["bound_total"] == expected["bound_total"]


def test_l1_error(cli):
    expected = cli_json(cli, "l1-error", "--probs", "0.2,0.3,0.5", "--n", 17)
    got = ilgap.bounds.l1_error([0.2, 0.3, 0.5], n=17)
    for key in ("expected_l1_error", "expected_tv", "han_bound", "uniform_asymptote"):
        assert got[key] == expected[key]
    uniform = ilgap.bounds.l1_error(states=4, n=9)
    assert uniform == pytest.approx(
        {k: v for k, v in cli_json(cli, "l1-error", "-S", 4, "--n", 9).items()
         if k in uniform}, rel=0, abs=0)
    with pytest.raises(ilgap.InputError, match="exactly one"):
        ilgap.bounds.l1_error(n=3)


def test_theorem_main(cli, tmp_path):
    mdp = ilgap.instance("re-lower-bound", n=40, horizon=6)
    instance, csv = tmp_path / "re.json", tmp_path / "d.csv"
    mdp.save(str(instance))
    data = ilgap.sample(mdp, 40, seed=2)
    data.save(str(csv))
    expected = cli_json(cli, "theorem-main", "-i", instance, "-d", csv, "--split", 0.25,
                        "--n-rep", 100)
    got = ilgap.bounds.theorem_main(mdp, data, split=0.25, n_rep=100)
    for key in ("d1", "log_fmax", "log_factor", "L1", "L2", "L3", "tail", "total",
                "non_membership", "expected_missing_mass_d1", "re_tabular_bound"):
        assert got[key] == expected[key], key
    assert ilgap.bounds.theorem_main(mdp, data)["replay_rollouts"] == np.inf
