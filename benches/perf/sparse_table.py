#!/usr/bin/env python3
"""Summary of benches/perf/sparse.sh: one row per solve, then the fitted
growth exponents and the HiGHS comparison. Usage: sparse_table.py OUT_DIR"""
import glob
import json
import os
import sys


def main(out):
    print("| H | S | successors | window | normal equations | ordering, factorisation | CPU s "
          "| iterations | peak RSS MB | nnz(L) | relative gap |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    rows = []
    for path in glob.glob(os.path.join(out, "H*.json")):
        if os.path.getsize(path) == 0:
            continue
        doc = json.load(open(path))
        for r in doc["solves"]:
            rows.append((r["H"], r["S"], doc["successors"], doc["window"], r["normal"],
                         f'{r.get("ordering", "-")}, {r.get("factorisation", "-")}'
                         if r["normal"] == "sparse" else r["kernels"],
                         r["cpu_seconds"], r["lp_iterations"], r["peak_rss_mb"],
                         r["factor_nonzeros"], r["relative_gap"]))
    for r in sorted(rows):
        print("| {} | {} | {} | {} | {} | {} | {:.2f} | {} | {:.0f} | {:.3g} | {:.1e} |".format(*r))
    for path in sorted(glob.glob(os.path.join(out, "H*.failed"))):
        print(f"{os.path.basename(path)[:-len('.failed')]}: {open(path).read().strip()}")
    for name in ("growth-dense", "growth-sparse", "growth-sparse-ring"):
        path = os.path.join(out, name + ".json")
        if os.path.exists(path) and os.path.getsize(path) > 0:
            doc = json.load(open(path))
            print(f"{name}: S^{doc['exponent_S']:.2f} {doc['exponent_S_ci']}, "
                  f"H^{doc.get('exponent_H', float('nan')):.2f} {doc.get('exponent_H_ci')}")
    for path in sorted(glob.glob(os.path.join(out, "highs-H*[0-9].time"))):
        base = path[:-len(".time")]
        line = os.path.basename(base) + ": highs-ipm " + capped_run(base, "objective")
        for ne in ("dense", "sparse"):
            if os.path.exists(f"{base}-{ne}.time"):
                line += f"; {ne} " + capped_run(f"{base}-{ne}", "objective")
        print(line)


def capped_run(base, key):
    """One solve of sparse.sh's capped(): CPU and peak RSS of the process,
    and the solve's own figures if it finished within the cap."""
    user, system, rss, wall = open(base + ".time").read().split()[-4:]
    text = f"{float(user) + float(system):.1f} s CPU, {float(wall):.0f} s wall, " \
           f"peak RSS {int(rss) / 1024:.0f} MB, "
    if not os.path.exists(base + ".json"):
        return text + "not finished"
    doc = json.load(open(base + ".json"))
    if "solve_cpu_seconds" in doc:
        text += f"solve {doc['solve_cpu_seconds']:.2f} s CPU, {doc['lp_iterations']} iterations, "
    return text + f"{key} {doc[key]:.10g}"

if __name__ == "__main__":
    main(sys.argv[1])
