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
    for path in sorted(glob.glob(os.path.join(out, "highs-H*.time"))):
        base = path[:-len(".time")]
        user, system, rss = open(path).read().split()[-3:]
        highs = json.load(open(base + ".json")) if os.path.exists(base + ".json") else None
        line = f"{os.path.basename(base)}: highs-ipm {float(user) + float(system):.1f} s CPU, " \
               f"peak RSS {int(rss) / 1024:.0f} MB, " + \
               (f"objective {highs['objective']:.10g}" if highs else "not finished")
        for ne in ("dense", "sparse"):
            if os.path.exists(f"{base}-{ne}.json"):
                d = json.load(open(f"{base}-{ne}.json"))
                line += f"; {ne} {d['solve_cpu_seconds']:.2f} s, objective {d['objective']:.10g}"
        print(line)


if __name__ == "__main__":
    main(sys.argv[1])
