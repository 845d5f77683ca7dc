#!/usr/bin/env python3
"""DTW oracle and timing reference for `mothnav_harness::fit::dtw` (dtaidistance, C).

Run:  python scripts/dtw_reference.py        (needs `pip install dtaidistance numpy`)

1. Prints dtaidistance's DTW distances for the deterministic test series below; the values are
   pasted into `harness/src/fit/dtw.rs` (test `matches_dtaidistance`). dtaidistance accumulates
   squared Euclidean local costs and reports the square root; its `window = r + 1` is our band
   radius `r` (see the module docs).
2. Times `dtw_ndim.distance_fast` for n = m = 1000, 3D, full and band 100 (window 101), for the
   side-by-side comparison with `cargo bench --bench dtw`.
"""
import timeit

import numpy as np
from dtaidistance import dtw_ndim


def series(n, phase):
    """The same formula as `test_series` in dtw.rs and benches/dtw.rs."""
    i = np.arange(n, dtype=np.float64)
    return np.stack(
        [np.sin(0.013 * i + phase), np.cos(0.021 * i + 2.0 * phase), np.sin(0.007 * i + 1.0) * (1.0 + phase)],
        axis=1,
    )


def main():
    print("# n, m, band r (None = full), dtaidistance distance")
    for n, m, r in [(50, 50, None), (50, 50, 5), (40, 65, None), (40, 65, 3), (65, 40, 0), (1000, 1000, 100)]:
        a, b = series(n, 0.0), series(m, 0.5)
        window = None if r is None else r + 1
        d = dtw_ndim.distance_fast(a, b, window=window)
        print(f"({n}, {m}, {r}), {d!r}")
    a, b = series(1000, 0.0), series(1000, 0.5)
    for label, window in [("full", None), ("band 100", 101)]:
        reps = 50
        t = min(timeit.repeat(lambda: dtw_ndim.distance_fast(a, b, window=window), number=reps, repeat=5)) / reps
        print(f"dtaidistance distance_fast n=m=1000 3D {label}: {t * 1e3:.3f} ms")


if __name__ == "__main__":
    main()
