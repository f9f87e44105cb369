#!/usr/bin/env python3
"""RE under each margin oracle, cell by cell, from linear sweeps of one preset
run with --epsilon exact, bound and held-out (the same datasets: trials are
paired). Prints a markdown table of cell means and the mean paired ratio of
each rule's RE metric to the exact oracle's, beside MM's counterpart (the
same column with mm_ for re_, where there is one), which no oracle changes.

    python3 benches/linear/oracle_table.py METRIC exact=DIR bound=DIR held-out=DIR
"""
import csv
import math
import sys
from collections import defaultdict


def read(directory):
    with open(f"{directory}/trials.csv", newline="") as f:
        return {(r["dimension"], r["horizon"], r["n"], r["trial"]): r for r in csv.DictReader(f)}


def value(row, metric):
    text = row[metric]
    return float(text) if text not in ("", "nan") else math.nan


def main():
    metric, *labelled = sys.argv[1:]
    names, dirs = zip(*(a.split("=", 1) for a in labelled))
    exact, *rules = [read(d) for d in dirs]
    for rows in rules:
        if rows.keys() != exact.keys():
            sys.exit("oracle_table: the sweeps do not have the same trials")
    if names[0] != "exact":
        sys.exit("oracle_table: the first directory is the exact oracle's (exact=DIR)")
    cells = defaultdict(list)
    for key in exact:
        cells[key[:3]].append(key)
    mm_metric = "mm_" + metric.removeprefix("re_")
    mm_columns = [mm_metric] if mm_metric in next(iter(exact.values())) else []
    header = [f"{metric} ({n})" for n in names] + mm_columns
    print("| d | H | N | " + " | ".join(header) + " |")
    print("|---" * (3 + len(header)) + "|")
    for cell in sorted(cells, key=lambda c: tuple(map(int, c))):
        keys = cells[cell]
        means = []
        for rows in [exact] + rules:
            means.append(sum(value(rows[k], metric) for k in keys) / len(keys))
        means += [sum(value(exact[k], c) for k in keys) / len(keys) for c in mm_columns]
        print(f"| {' | '.join(cell)} | " + " | ".join(f"{m:.4g}" for m in means) + " |")
    for name, rows in zip(names[1:], rules):
        ratios = [value(rows[k], metric) / value(exact[k], metric) for k in exact
                  if value(exact[k], metric) > 0]
        geo = math.exp(sum(math.log(r) for r in ratios if r > 0) / max(1, len(ratios)))
        print(f"\n{name}: geometric mean of {metric} / exact's over {len(ratios)} trials: {geo:.3g}")


if __name__ == "__main__":
    main()
