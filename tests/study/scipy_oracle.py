#!/usr/bin/python3
"""The oracle of tests/study: SciPy's statistics on MEASURES.csv, written as STATS.json would hold them.

usage: scipy_oracle.py MEASURES.csv ORACLE.json

An independent implementation of what `aramis-cli study stats` computes (docs/study.md): Friedman by
scipy.stats.friedmanchisquare (k = 2, which SciPy refuses, by the same formula with scipy.stats.chi2),
Wilcoxon by scipy.stats.wilcoxon (method "exact" up to 50 pairs without zero or tied differences,
"approx" otherwise: zero differences dropped, no continuity correction), Holm and the rank-biserial correlation written out here.
"""
import csv
import json
import sys

import numpy as np
from scipy import stats


def friedman(cols):
    if len(cols) >= 3:
        r = stats.friedmanchisquare(*cols)
        return float(r.statistic), float(r.pvalue)
    data = np.array(cols, dtype=float).T
    n, k = data.shape
    ranks = np.array([stats.rankdata(row) for row in data])
    ties = sum(t * (t * t - 1) for row in data for t in np.unique(row, return_counts=True)[1] if t > 1)
    c = 1 - ties / (k * (k * k - 1) * n)
    if c <= 0:
        return 0.0, 1.0
    chisq = (12.0 / (k * n * (k + 1)) * np.sum(ranks.sum(axis=0) ** 2) - 3 * n * (k + 1)) / c
    return float(chisq), float(stats.chi2.sf(chisq, k - 1))


def wilcoxon(a, b):
    """SciPy's test, exact where docs/study.md says so: at most 50 pairs, no zero and no tied |a - b|."""
    d = np.array(a) - np.array(b)
    nz = d[d != 0]
    if nz.size == 0:
        return 0.0, 1.0, 0.0, 0, "exact"
    exact = nz.size == d.size and d.size <= 50 and np.unique(np.abs(nz)).size == nz.size
    r = stats.wilcoxon(a, b, method="exact" if exact else "approx")
    ranks = stats.rankdata(np.abs(nz))
    w_plus, w_minus = ranks[nz > 0].sum(), ranks[nz < 0].sum()
    effect = float((w_plus - w_minus) / (w_plus + w_minus))
    return float(r.statistic), float(r.pvalue), effect, int(nz.size), "exact" if exact else "normal"


def holm(p):
    order = sorted(range(len(p)), key=lambda i: p[i])
    out, running = [0.0] * len(p), 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (len(p) - rank) * p[i]))
        out[i] = running
    return out


def main():
    rows = list(csv.DictReader(open(sys.argv[1])))
    conditions, measures = [], []
    for r in rows:
        if r["condition"] not in conditions:
            conditions.append(r["condition"])
        if r["measure"] not in measures:
            measures.append(r["measure"])
    out = {}
    for m in measures:
        subjects = []
        for r in rows:
            if r["measure"] == m and r["subject"] not in subjects:
                subjects.append(r["subject"])
        value = {(r["subject"], r["condition"]): float(r["value"]) for r in rows if r["measure"] == m}
        cols = [[value[(s, c)] for s in subjects] for c in conditions]
        stat, p = friedman(cols)
        pairs = []
        for i, a in enumerate(conditions):
            for b in conditions[i + 1:]:
                w = wilcoxon(cols[i], cols[conditions.index(b)])
                pairs.append({"a": a, "b": b, "statistic": w[0], "p": w[1], "effect_size": w[2], "n": w[3],
                              "method": w[4]})
        for pair, adjusted in zip(pairs, holm([q["p"] for q in pairs])):
            pair["p_holm"] = adjusted
        out[m] = {"friedman": {"statistic": stat, "p": p, "n": len(subjects), "k": len(conditions)},
                  "wilcoxon": pairs}
    json.dump(out, open(sys.argv[2], "w"))


if __name__ == "__main__":
    main()
