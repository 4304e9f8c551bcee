"""The statistics of docs/results/ROBUST.md: a percentile bootstrap interval of
a mean and the exact paired Wilcoxon signed-rank test, written out here since
the machine has numpy but not scipy. tests/scripts/robust_stats_test.py checks
both on samples whose answers are known.
"""
import itertools

import numpy

BOOTSTRAP_RESAMPLES = 10000
BOOTSTRAP_SEED = 20240607  # fixed, so a rerun gives the same intervals


def bootstrap_interval(values, level=0.95, resamples=BOOTSTRAP_RESAMPLES, seed=BOOTSTRAP_SEED):
    """The percentile bootstrap interval of the mean of VALUES: the means of
    RESAMPLES samples drawn with replacement, each as large as VALUES, and
    their (1 - level)/2 and (1 + level)/2 quantiles (numpy's linear
    interpolation). The same seed draws the same samples for every call, so
    two columns of the same size are resampled alike."""
    values = numpy.asarray(values, dtype=float)
    rng = numpy.random.default_rng(seed)
    picks = rng.integers(0, len(values), size=(resamples, len(values)))
    means = values[picks].mean(axis=1)
    tail = (1 - level) / 2
    low, high = numpy.quantile(means, [tail, 1 - tail])
    return float(low), float(high)


def signed_ranks(differences):
    """The ranks of |d| of the non-zero differences (ties: their mean rank),
    each with the sign of its difference."""
    nonzero = [d for d in differences if d != 0]
    order = sorted(range(len(nonzero)), key=lambda i: abs(nonzero[i]))
    ranks = [0.0] * len(nonzero)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and abs(nonzero[order[j + 1]]) == abs(nonzero[order[i]]):
            j += 1
        for k in range(i, j + 1):
            ranks[order[k]] = (i + j) / 2 + 1
        i = j + 1
    return [r if d > 0 else -r for r, d in zip(ranks, nonzero)]


def wilcoxon_exact(xs, ys):
    """The exact two-sided paired Wilcoxon signed-rank test of XS against YS.

    Zero differences are dropped (Wilcoxon's rule) and tied |differences|
    share their mean rank. W+ is the sum of the positive differences' ranks;
    under the null hypothesis every sign pattern of the ranks is equally
    likely, so the p value is the share of the 2^n patterns whose W+ lies at
    least as far from its mean n(n+1)/4 as the observed one, counted exactly.
    With n = 5 the smallest p is 2/32 = 0.0625. Returns (W+, n, p); p is 1
    when every difference is zero."""
    ranks = signed_ranks([x - y for x, y in zip(xs, ys)])
    n = len(ranks)
    magnitudes = [abs(r) for r in ranks]
    observed = sum(r for r in ranks if r > 0)
    centre = sum(magnitudes) / 2
    distance = abs(observed - centre)
    extreme = 0
    for signs in itertools.product((0, 1), repeat=n):
        w = sum(m for m, s in zip(magnitudes, signs) if s)
        # Ranks are halves at worst, so the sums are exact in doubles.
        if abs(w - centre) >= distance:
            extreme += 1
    return observed, n, extreme / 2 ** n
