#!/usr/bin/env python3
"""NumPy + SciPy (HiGHS) baseline for ilgap's tabular estimators.

The same mathematics as ilgap (docs/conventions.md): BC, empirical TV moment matching
(MM) and replay estimation (RE, Algorithm 1 with the tabular oracle, N_rep = oo,
second term over D2), the TV-matching LP written exactly as
core/include/ilgap/tv_matching.hpp writes it (occupancy d >= 0, slacks w >= 0,
cover rows w + d >= tau, objective sum_t 1/2 (1 - sum tau_t) + sum w), solved
with scipy.optimize.linprog(method="highs"), the policy read off the optimal
occupancy and re-evaluated exactly.

Subcommands
  check INSTANCE.json DATA.csv [...]   solve BC/MM/RE on ilgap's files and print
                                       JSON (compare with `ilgap solve --json`)
  throughput --trials K                time the mm-lower-bound grid
                                       H in {8,16,32} x N in {25,...,6400} on K
                                       trials per cell (one core), print JSON
  lp INSTANCE.json DATA.csv            time one MM LP with HiGHS (scale bench)
"""
import argparse
import json
import math
import sys
import time

import numpy as np
import scipy
import scipy.sparse as sp
from scipy.optimize import linprog


# ---------------------------------------------------------------- instances
class Mdp:
    """Dense non-stationary tabular MDP: P[t] (S, A, S) for t < H-1, R[t] (S, A)."""

    def __init__(self, name, H, S, A, rho, P, R, expert):
        self.name, self.H, self.S, self.A = name, H, S, A
        self.rho = np.asarray(rho, dtype=float)
        self.P = P            # list of H-1 arrays (S, A, S)
        self.R = R            # array (H, S, A)
        self.expert = expert  # int array (H, S)


def mm_lower_bound(H, N):
    """Theorem tvlb, as instances/src/lower_bounds.cpp builds it."""
    S = A = 2
    minority = 1.0 / math.sqrt(N)
    rho = [1.0 - minority, minority]
    first = np.zeros((S, A, S))
    for s in range(S):
        for a in range(A):
            if s == 1 and a == 1:
                first[s, a, 1] = 1.0
            else:
                first[s, a, :] = 0.5
    absorbing = np.zeros((S, A, S))
    for s in range(S):
        absorbing[s, :, s] = 1.0
    P = [first] + [absorbing] * (H - 2)
    R = np.zeros((H, S, A))
    R[1:, 0, :] = 1.0
    expert = np.zeros((H, S), dtype=np.int64)
    return Mdp("mm-lower-bound", H, S, A, rho, P, R, expert)


def read_instance(path):
    with open(path) as f:
        doc = json.load(f)
    H, S, A = doc["horizon"], doc["states"], doc["actions"]
    steps = doc["transitions"]
    P = []
    shared = None
    for t in range(H - 1):
        if len(steps) == 1 and shared is not None:
            P.append(shared)
            continue
        k = np.zeros((S, A, S))
        for s, a, n, p in steps[0 if len(steps) == 1 else t]:
            k[s, a, n] += p
        if len(steps) == 1:
            shared = k
        P.append(k)
    R = np.zeros((H, S, A))
    rewards = doc["rewards"]
    for t in range(H):
        for s, a, r in rewards[0 if len(rewards) == 1 else t]:
            R[t, s, a] = r
    ex = doc["expert"]
    expert = np.array([ex[0 if len(ex) == 1 else t] for t in range(H)], dtype=np.int64)
    return Mdp(doc["name"], H, S, A, doc["initial"], P, R, expert)


def read_dataset(path, H):
    raw = np.loadtxt(path, delimiter=",", skiprows=1, dtype=np.int64, ndmin=2)
    N = int(raw[:, 0].max()) + 1
    states = np.zeros((N, H), dtype=np.int64)
    actions = np.zeros((N, H), dtype=np.int64)
    states[raw[:, 0], raw[:, 1]] = raw[:, 2]
    actions[raw[:, 0], raw[:, 1]] = raw[:, 3]
    return states, actions


def sample(mdp, N, rng):
    """N expert rollouts by inverse-CDF draws, vectorised over trajectories."""
    H = mdp.H
    states = np.empty((N, H), dtype=np.int64)
    actions = np.empty((N, H), dtype=np.int64)
    s = np.minimum(np.searchsorted(np.cumsum(mdp.rho), rng.random(N), side="right"), mdp.S - 1)
    for t in range(H):
        a = mdp.expert[t, s]
        states[:, t], actions[:, t] = s, a
        if t + 1 < H:
            cdf = np.cumsum(mdp.P[t][s, a, :], axis=1)
            s = np.minimum((rng.random(N)[:, None] >= cdf).sum(axis=1), mdp.S - 1)
    return states, actions


# ---------------------------------------------------------------- estimators
def occupancy(mdp, policy):
    d = np.empty((mdp.H, mdp.S, mdp.A))
    state = mdp.rho.copy()
    for t in range(mdp.H):
        d[t] = policy[t] * state[:, None]
        if t + 1 < mdp.H:
            state = np.einsum("sa,san->n", d[t], mdp.P[t])
    return d


def counts(mdp, states, actions):
    c = np.zeros((mdp.H, mdp.S, mdp.A))
    t = np.broadcast_to(np.arange(mdp.H), states.shape)
    np.add.at(c, (t, states, actions), 1.0)
    return c


def behavioural_cloning(mdp, states, actions):
    c = counts(mdp, states, actions)
    policy = np.full((mdp.H, mdp.S, mdp.A), 1.0 / mdp.A)
    seen = c.max(axis=2) > 0
    best = c.argmax(axis=2)
    policy[seen] = 0.0
    tt, ss = np.nonzero(seen)
    policy[tt, ss, best[tt, ss]] = 1.0
    return policy


def replay_target(mdp, states, actions, split=0.5):
    N = states.shape[0]
    n1 = min(max(int(math.floor(split * N)), 1), N - 1)
    s1, a1, s2, a2 = states[:n1], actions[:n1], states[n1:], actions[n1:]
    member = np.zeros((mdp.H, mdp.S))
    member[np.broadcast_to(np.arange(mdp.H), s1.shape), s1] = 1.0
    bc = behavioural_cloning(mdp, s1, a1)
    term = np.empty((mdp.H, mdp.S, mdp.A))
    carried = mdp.rho.copy()
    for t in range(mdp.H):
        term[t] = bc[t] * (carried * member[t])[:, None]
        if t + 1 < mdp.H:
            carried = np.einsum("sa,san->n", term[t], mdp.P[t])
    prefix = np.cumprod(member[np.arange(mdp.H)[None, :], s2], axis=1)
    residual = np.zeros((mdp.H, mdp.S, mdp.A))
    t = np.broadcast_to(np.arange(mdp.H), s2.shape)
    np.add.at(residual, (t, s2, a2), (1.0 - prefix) / s2.shape[0])
    return term + residual, bc


class TvLp:
    """The TV-matching LP of tv_matching.hpp in linprog's form, built once per instance."""

    def __init__(self, mdp):
        H, S, A = mdp.H, mdp.S, mdp.A
        cells = H * S * A
        col = lambda t, s, a: (t * S + s) * A + a
        rows, cols, vals = [], [], []
        b = []
        r = 0
        for s in range(S):
            for a in range(A):
                rows.append(r), cols.append(col(0, s, a)), vals.append(1.0)
            b.append(mdp.rho[s])
            r += 1
        for t in range(1, H):
            for n in range(S):
                for a in range(A):
                    rows.append(r), cols.append(col(t, n, a)), vals.append(1.0)
                ps, pa = np.nonzero(mdp.P[t - 1][:, :, n])
                for s, a in zip(ps, pa):
                    rows.append(r), cols.append(col(t - 1, s, a)), vals.append(-mdp.P[t - 1][s, a, n])
                b.append(0.0)
                r += 1
        self.A_eq = sp.csr_matrix((vals, (rows, cols)), shape=(r, 2 * cells))
        self.b_eq = np.array(b)
        eye = sp.identity(cells, format="csr")
        self.A_ub = -sp.hstack([eye, eye], format="csr")  # -(d + w) <= -tau
        self.c = np.concatenate([np.zeros(cells), np.ones(cells)])
        self.cells = cells
        self.mdp = mdp

    def solve(self, target, fallback, options=None):
        mdp = self.mdp
        constant = float(np.sum(0.5 * (1.0 - target.reshape(mdp.H, -1).sum(axis=1))))
        start = time.perf_counter()
        options = dict(options or {"primal_feasibility_tolerance": 1e-10,
                                   "dual_feasibility_tolerance": 1e-10})
        method = {"simplex": "highs-ds", "ipm": "highs-ipm"}.get(options.pop("solver", ""), "highs")
        res = linprog(self.c, A_ub=self.A_ub, b_ub=-target.reshape(-1), A_eq=self.A_eq,
                      b_eq=self.b_eq, bounds=(0, None), method=method, options=options)
        seconds = time.perf_counter() - start
        if res.status != 0:
            raise RuntimeError(f"linprog: {res.message}")
        d = np.maximum(res.x[: self.cells].reshape(mdp.H, mdp.S, mdp.A), 0.0)
        mass = d.sum(axis=2, keepdims=True)
        policy = np.where(mass > 0, d / np.where(mass > 0, mass, 1.0), fallback)
        occ = occupancy(mdp, policy)
        objective = 0.5 * np.abs(occ - target).sum()
        lp_objective = res.fun + constant
        residual = abs(objective - lp_objective) / max(1.0, abs(lp_objective))
        return policy, occ, objective, lp_objective, residual, seconds


def estimates(mdp, states, actions, lp, expert_occ, expert_value):
    out = {}
    bc = behavioural_cloning(mdp, states, actions)
    occ = occupancy(mdp, bc)
    out["bc"] = {"gap": expert_value - float((occ * mdp.R).sum()),
                 "worst_case_gap": 0.5 * float(np.abs(expert_occ - occ).sum())}
    N = states.shape[0]
    target_mm = counts(mdp, states, actions) / N
    target_re, bc1 = replay_target(mdp, states, actions)
    for name, target, fallback in (("mm", target_mm, bc), ("re", target_re, bc1)):
        _, occ, objective, _, residual, seconds = lp.solve(target, fallback)
        out[name] = {"gap": expert_value - float((occ * mdp.R).sum()),
                     "worst_case_gap": 0.5 * float(np.abs(expert_occ - occ).sum()),
                     "estimation_error": 0.5 * float(np.abs(expert_occ - target).sum()),
                     "objective": float(objective), "certificate_residual": float(residual),
                     "lp_seconds": seconds}
    return out


def expert_reference(mdp):
    policy = np.zeros((mdp.H, mdp.S, mdp.A))
    policy[np.arange(mdp.H)[:, None], np.arange(mdp.S)[None, :], mdp.expert] = 1.0
    occ = occupancy(mdp, policy)
    return occ, float((occ * mdp.R).sum())


# ---------------------------------------------------------------- commands
def cmd_check(args):
    mdp = read_instance(args.instance)
    lp = TvLp(mdp)
    occ, value = expert_reference(mdp)
    results = []
    for path in args.data:
        states, actions = read_dataset(path, mdp.H)
        results.append({"data": path, "estimates": estimates(mdp, states, actions, lp, occ, value)})
    json.dump(results, sys.stdout, indent=1)
    print()


def cmd_throughput(args):
    rng = np.random.default_rng(args.seed)
    cells = []
    start_all = time.perf_counter()
    for H in args.horizons:
        for N in args.n:
            start = time.perf_counter()
            mdp = mm_lower_bound(H, N)   # per cell, like a sweep cell
            lp = TvLp(mdp)
            occ, value = expert_reference(mdp)
            for _ in range(args.trials):
                states, actions = sample(mdp, N, rng)
                estimates(mdp, states, actions, lp, occ, value)
            cells.append({"H": H, "N": N, "trials": args.trials,
                          "seconds": time.perf_counter() - start})
    total = time.perf_counter() - start_all
    # Extrapolation to `full_trials` per cell: each cell's per-trial time times full_trials.
    full = sum(c["seconds"] / c["trials"] * args.full_trials for c in cells)
    json.dump({"scipy": scipy.__version__, "numpy": np.__version__, "cells": cells,
               "measured_trials": args.trials * len(cells), "measured_seconds": total,
               "trials_per_second": args.trials * len(cells) / total,
               "extrapolated_seconds_for_full_grid": full,
               "full_grid_trials": args.full_trials * len(cells)}, sys.stdout, indent=1)
    print()


def cmd_lp(args):
    mdp = read_instance(args.instance)
    states, actions = read_dataset(args.data, mdp.H)
    start = time.perf_counter()
    lp = TvLp(mdp)
    build = time.perf_counter() - start
    # On stderr before the solve, so a run stopped by a time limit still shows it.
    print(f"build_seconds {build:.1f}", file=sys.stderr, flush=True)
    bc = behavioural_cloning(mdp, states, actions)
    target = counts(mdp, states, actions) / states.shape[0]
    options = {"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10}
    if args.solver != "default":
        options["solver"] = args.solver
    _, _, objective, lp_objective, residual, seconds = lp.solve(target, bc, options)
    json.dump({"H": mdp.H, "S": mdp.S, "A": mdp.A, "build_seconds": build,
               "solve_seconds": seconds, "objective": objective, "lp_objective": lp_objective,
               "certificate_residual": residual, "solver": args.solver}, sys.stdout, indent=1)
    print()


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    c = sub.add_parser("check")
    c.add_argument("instance")
    c.add_argument("data", nargs="+")
    c.set_defaults(run=cmd_check)
    t = sub.add_parser("throughput")
    t.add_argument("--trials", type=int, default=4)
    t.add_argument("--full-trials", type=int, default=200)
    t.add_argument("--horizons", type=int, nargs="+", default=[8, 16, 32])
    t.add_argument("--n", type=int, nargs="+", default=[25, 100, 400, 1600, 6400])
    t.add_argument("--seed", type=int, default=1)
    t.set_defaults(run=cmd_throughput)
    l = sub.add_parser("lp")
    l.add_argument("instance")
    l.add_argument("data")
    l.add_argument("--solver", default="default", choices=["default", "simplex", "ipm"])
    l.set_defaults(run=cmd_lp)
    args = parser.parse_args()
    args.run(args)


if __name__ == "__main__":
    main()
