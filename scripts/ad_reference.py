#!/usr/bin/env python3
"""Anderson–Darling k-sample oracle for `mothnav_harness::stats::anderson_darling` (scipy).

Run:  python scripts/ad_reference.py        (needs `pip install scipy numpy`)

Prints, for a few fixed sample sets (values rounded to 3 decimals so that ties occur and Rust
can hold them exactly as literals), scipy's `anderson_ksamp` (midrank = default): the statistic,
the critical values at 25/10/5/2.5/1/0.5/0.1 % and the p-value (scipy >= 1.9 interpolates
log(p) quadratically between the critical values and caps p at 0.25 / floors it at 0.001).
The output is pasted into the test `matches_scipy` in anderson_darling.rs.
"""
import warnings

import numpy as np
import scipy
from scipy import stats


def cases():
    rng = np.random.default_rng(20240611)
    r = lambda a: np.round(a, 3)
    return [
        ("two_normal_shifted", [r(rng.normal(0.0, 1.0, 12)), r(rng.normal(0.6, 1.0, 15))]),
        ("three_with_ties", [r(rng.integers(0, 6, 10) * 0.5), r(rng.integers(0, 6, 9) * 0.5),
                             r(rng.integers(1, 7, 11) * 0.5)]),
        ("clearly_different", [r(rng.normal(0.0, 1.0, 20)), r(rng.normal(3.0, 1.0, 20))]),
        ("same_distribution", [r(rng.normal(0.0, 1.0, 30)), r(rng.normal(0.0, 1.0, 25)),
                               r(rng.normal(0.0, 1.0, 28)), r(rng.normal(0.0, 1.0, 22))]),
        ("r2_like_four_configs", [r(rng.normal(m, 0.05, 19)) for m in (0.59, 0.62, 0.6, 0.64)]),
    ]


def rust_vec(a):
    return "&[" + ", ".join(f"{v:.3f}" for v in a) + "]"


def main():
    print(f"// scipy {scipy.__version__}, numpy {np.__version__}")
    for name, samples in cases():
        # Re-parse the printed decimals so scipy sees exactly the doubles Rust parses.
        samples = [np.array([float(f"{v:.3f}") for v in s]) for s in samples]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = stats.anderson_ksamp(samples)
        print(f"// {name}")
        print("(")
        print("    &[" + ", ".join(rust_vec(s) for s in samples) + "],")
        print(f"    {float(res.statistic)!r},")
        print("    [" + ", ".join(repr(float(c)) for c in res.critical_values) + "],")
        print(f"    {float(res.pvalue)!r},")
        print("),")


if __name__ == "__main__":
    main()
