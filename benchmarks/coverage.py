"""How often a 95 % interval of a mean paired difference covers the truth, at the pair counts
of the shipped campaigns (prints a table; not a test). The intervals: the t interval the
campaign reports use (hexapod_studies.stats.mean_ci), the percentile bootstrap they used
before, and scipy's BCa bootstrap; the differences: normal, and skewed (lognormal, sigma 1,
centred), as a measure like slippage can be. Also the share of designs in which the
two-sided Wilcoxon signed-rank test can reject at all (its smallest p, 2 / 2^n, below 0.05).

    source scripts/env.sh && python benchmarks/coverage.py [--designs 2000]
"""
import argparse
import math

from hexapod_studies.stats import mean_ci, smallest_p
import numpy as np
from scipy import stats as st

PAIRS = (3, 5, 6, 10, 20, 40)


def percentile(d: np.ndarray, rng: np.random.Generator, n: int = 2000) -> tuple:
    means = d[rng.integers(0, len(d), (n, len(d)))].mean(axis=1)
    return tuple(np.quantile(means, [0.025, 0.975]))


def bca(d: np.ndarray, rng: np.random.Generator) -> tuple:
    if np.all(d == d[0]):
        return d[0], d[0]
    r = st.bootstrap((d,), np.mean, method='BCa', n_resamples=2000, random_state=rng)
    return r.confidence_interval.low, r.confidence_interval.high


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--designs', type=int, default=2000, help='simulated campaigns per cell')
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    skew_mean = math.exp(0.5)                    # lognormal(0, 1)'s mean
    draws = {'normal': lambda n: rng.normal(0.0, 1.0, n),
             'skewed': lambda n: rng.lognormal(0.0, 1.0, n) - skew_mean}
    print(f'coverage of a nominal 95 % interval ({args.designs} designs a cell; BCa on '
          f'{args.designs // 4})')
    print('| pairs | differences | t (reports) | percentile bootstrap (before) | BCa | '
          'signed-rank can reject |')
    print('| ---: | --- | ---: | ---: | ---: | --- |')
    for n in PAIRS:
        for name, draw in draws.items():
            hit = {'t': 0, 'pct': 0, 'bca': 0}
            for k in range(args.designs):
                d = draw(n)
                lo, hi = mean_ci(d)[1:]
                hit['t'] += lo <= 0.0 <= hi
                lo, hi = percentile(d, rng)
                hit['pct'] += lo <= 0.0 <= hi
                if k < args.designs // 4:
                    lo, hi = bca(d, rng)
                    hit['bca'] += lo <= 0.0 <= hi
            can = 'yes' if smallest_p(n) < 0.05 else f'no (p >= {smallest_p(n):.4f})'
            print(f'| {n} | {name} | {hit["t"] / args.designs:.3f} | '
                  f'{hit["pct"] / args.designs:.3f} | '
                  f'{hit["bca"] / (args.designs // 4):.3f} | {can} |')


if __name__ == '__main__':
    main()
