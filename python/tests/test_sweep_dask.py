"""mothnav.sweep on a Dask LocalCluster of two workers: the merge equals the CLI's
`sweep run --all` merge byte for byte, also when a worker is killed mid-sweep."""

import os
import signal
import subprocess
import threading
import time
from pathlib import Path

import distributed
import pytest

import mothnav.sweep

# Two turbulence intensities × two strategies × 12 flights in shards of 3: 16 shards of short
# flights.
SPEC = """seed = 5
flights = 12
shard_flights = 3
strategies = ["liberzon", "benelli"]

[base]
puffs.warmup = 9.0
flight.time_limit = 3.0
flight.flights_per_plume = 1

[grid]
"wind.turbulence_intensity" = [0.03, 0.1]
"""

OUTPUTS = ["flights.parquet", "cells.csv", "figures/success.svg", "figures/success.png"]


def sh(cli, *args):
    done = subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done.stdout


def planned(cli, root: Path, name: str) -> Path:
    spec = root / f"{name}.toml"
    spec.write_text(SPEC)
    sh(cli, "sweep", "plan", spec, "--out", root / name)
    return root / name


def merged(cli, sweep: Path) -> dict:
    out = sweep.with_name(sweep.name + "-merged")
    sh(cli, "sweep", "merge", sweep, "--out", out)
    return {name: (out / name).read_bytes() for name in OUTPUTS}


@pytest.fixture(scope="module")
def reference(cli, tmp_path_factory):
    """The merge of `mothnav sweep run --all`."""
    root = tmp_path_factory.mktemp("reference")
    sweep = planned(cli, root, "all")
    sh(cli, "sweep", "run", sweep, "--all")
    return merged(cli, sweep)


@pytest.fixture
def cluster():
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        yield cluster, client


def test_a_local_cluster_sweep_merges_to_the_cli_bytes(cli, reference, cluster, tmp_path):
    _, client = cluster
    sweep = planned(cli, tmp_path, "dask")
    ids = mothnav.sweep.run(sweep, client, cli=cli)
    assert ids == list(range(16))
    assert merged(cli, sweep) == reference


def children(pid: int):
    """The processes `pid` started (from /proc), recursively."""
    found = []
    for task in Path(f"/proc/{pid}/task").glob("*"):
        try:
            kids = (task / "children").read_text().split()
        except OSError:
            continue
        for kid in map(int, kids):
            found += [kid, *children(kid)]
    return found


def test_a_worker_killed_mid_sweep_still_gives_the_same_merge(cli, reference, cluster, tmp_path):
    local, client = cluster
    sweep = planned(cli, tmp_path, "killed")
    shards = sweep / "shards"
    killed = {}

    def kill_one_worker():
        # As soon as the first shard is done, SIGKILL one worker process and the shard it is
        # flying, as when a node dies.
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not any(shards.glob("*.done")):
            time.sleep(0.005)
        nanny = next(iter(local.workers.values()))
        pid = nanny.process.process.pid
        victims = [pid, *children(pid)]
        killed["done_before"] = len(list(shards.glob("*.done")))
        for p in victims:
            try:
                os.kill(p, signal.SIGKILL)
            except ProcessLookupError:
                pass
        killed["pids"] = victims

    killer = threading.Thread(target=kill_one_worker)
    killer.start()
    mothnav.sweep.run(sweep, client, cli=cli)
    killer.join()
    assert killed["pids"], "no worker was killed"
    assert killed["done_before"] < 16, "the sweep finished before a worker could be killed"
    assert merged(cli, sweep) == reference
