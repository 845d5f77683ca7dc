"""Every long call releases the GIL: while it runs in another thread, this thread keeps running
Python for much of the call.

With the GIL held, the spinning thread would see the worker inside the call for at most a
switch interval or two: checked by hand with ``sorted()`` of 3 million floats, which holds the
GIL, at 0.7 % of its 2.9 s. Released, it is seen for the share of the call spent in Rust
without the GIL (measured: 96–100 % for the simulations and analyses, 70–93 % for the per-tick
kernels, which copy their input arrays while holding it). Each workload runs for a few tenths of
a second in the debug build CI installs, so that one switch interval (5 ms) is a small part of
it; the bar, a quarter of the call, is far from both.
"""

import threading
import time

import numpy as np
import pytest

import mothnav
from conftest import INSIDE_PLUME


@pytest.fixture(scope="module")
def scenario():
    return mothnav.Scenario.from_toml(INSIDE_PLUME)


@pytest.fixture(scope="module")
def tracks(scenario):
    t, _ = mothnav.simulate(scenario, "disturbed", 64, 5)
    return t


def seen_share(call) -> float:
    """The share of ``call``'s wall time during which this thread ran Python."""
    state = {"inside": False}
    span = []

    def work():
        t0 = time.perf_counter()
        state["inside"] = True
        call()
        state["inside"] = False
        span.append(time.perf_counter() - t0)

    worker = threading.Thread(target=work)
    first = last = None
    worker.start()
    while worker.is_alive():
        if state["inside"]:
            last = time.perf_counter()
            first = last if first is None else first
    worker.join()
    assert span, "the call raised in its thread"
    seen = 0.0 if first is None else last - first
    return seen / span[0]


@pytest.fixture(scope="module")
def ticks():
    """Sensor input for the per-tick kernels: odor every 97th of 2 million ticks, steady wind."""
    n = 2_000_000
    odor = np.zeros(n, dtype=bool)
    odor[::97] = True
    return odor, np.tile([0.25, 0.0, 0.0], (n, 1))


# Each call takes the scenario, the tracks and the ticks.
LONG_CALLS = {
    "simulate": lambda s, t, k: mothnav.simulate(s, "disturbed", 48, 1),
    "segment": lambda s, t, k: mothnav.segment(t),
    "eer": lambda s, t, k: [mothnav.eer(None, t, condition="disturbed") for _ in range(3)],
    "fit": lambda s, t, k: mothnav.fit(
        t.drop_columns(["phase"]).filter(np.isin(t["flight"], [0, 1])),
        runs=3, seed=2, scenario=s,
    ),
    "plume_stats": lambda s, t, k: mothnav.plume_stats(s, "undisturbed", 30.0, 1),
    # The native kernels: the wrappers' mapping of codes to phase names runs in Python.
    "Navigator.run": lambda s, t, k: mothnav.Navigator("liberzon", 1 / 75, 3)._inner.run(*k),
    "Navigator.run q16": lambda s, t, k: mothnav.Navigator(
        "liberzon", 1 / 75, 3, scalar="q16"
    )._inner.run(*k),
    "Follower.run": lambda s, t, k: mothnav.Follower(2.0, 1 / 75)._inner.run(k[1]),
    "Detector.run": lambda s, t, k: mothnav.Detector(1 / 75)._inner.run(k[1]),
}


@pytest.mark.parametrize("name", list(LONG_CALLS))
def test_long_calls_release_the_gil(scenario, tracks, ticks, name):
    call = LONG_CALLS[name]
    share = seen_share(lambda: call(scenario, tracks, ticks))
    assert share > 0.25, f"{name}: this thread ran for {share:.1%} of the call"
