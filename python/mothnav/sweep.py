"""Sweeps on a Dask cluster: each shard of a planned sweep is one task.

A sweep is planned, merged and inspected with the CLI (``mothnav sweep plan SPEC --out DIR``,
``mothnav sweep merge DIR --out OUT``, ``mothnav sweep status DIR``); :func:`run` flies its
shards on the workers of a ``dask.distributed`` client, each task running
``mothnav sweep run DIR --shard K`` on a shared file system. A shard's table is written
atomically with a done marker last, and a done shard is skipped, so a task that runs twice
(Dask retries the tasks of a worker that died) or a re-run after a failure leaves the same
bytes: the merge equals that of ``mothnav sweep run DIR --all``, whatever the cluster did.

On a batch cluster, dask-jobqueue gives the client::

    from dask_jobqueue import SLURMCluster
    cluster = SLURMCluster(cores=1, memory="2GB", walltime="02:00:00")
    cluster.scale(jobs=100)
    mothnav.sweep.run("sweep", Client(cluster))
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path
from typing import Any, List, Optional, Union

__all__ = ["run", "run_shard", "shard_ids", "find_cli"]

PathLike = Union[str, "os.PathLike[str]"]


def find_cli(cli: Optional[PathLike] = None) -> str:
    """The ``mothnav`` CLI: ``cli``, else ``$MOTHNAV_CLI``, else ``mothnav`` on the PATH."""
    found = cli or os.environ.get("MOTHNAV_CLI") or shutil.which("mothnav")
    if not found:
        raise FileNotFoundError(
            "no mothnav CLI: pass cli=, set MOTHNAV_CLI or put mothnav on the PATH "
            "(cargo install --path . in the repository)"
        )
    return os.fspath(found)


def shard_ids(plan_dir: PathLike) -> List[int]:
    """The shard numbers of the sweep planned in ``plan_dir`` (from its ``plan.json``)."""
    path = Path(plan_dir) / "plan.json"
    try:
        plan = json.loads(path.read_text())
    except OSError as e:
        raise FileNotFoundError(
            f"{path}: cannot read the sweep plan: {e} (run `mothnav sweep plan` first)"
        ) from e
    except ValueError as e:
        raise ValueError(f"{path}: not a sweep plan: {e}") from e
    return [int(shard["id"]) for shard in plan["shards"]]


def run_shard(plan_dir: str, shard: int, cli: str, threads: int = 1) -> int:
    """Flies shard ``shard`` of the sweep in ``plan_dir`` with the CLI on ``threads`` threads
    (nothing when it is done already); returns the shard number. Raises ``RuntimeError`` with
    the CLI's message when the shard fails."""
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    done = subprocess.run(
        [cli, "sweep", "run", plan_dir, "--shard", str(shard)],
        env=env,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    if done.returncode != 0:
        raise RuntimeError(f"shard {shard} of {plan_dir}: {done.stderr.strip()}")
    return shard


def run(
    plan_dir: PathLike,
    client: Any,
    *,
    cli: Optional[PathLike] = None,
    threads: int = 1,
    retries: int = 2,
) -> List[int]:
    """Flies every shard of the sweep planned in ``plan_dir`` on ``client``'s workers, one task
    per shard, and waits for all of them; returns the shard numbers.

    ``plan_dir`` must be on a file system that every worker sees, at the same path; ``cli`` is
    the ``mothnav`` executable on the workers (see :func:`find_cli`). Each task flies its shard
    on ``threads`` threads (one per Dask thread is right when a worker has as many threads as
    cores). A task that fails is retried ``retries`` times; one lost with its worker is
    rescheduled by Dask. Merge afterwards with ``mothnav sweep merge``.
    """
    plan_dir = os.path.abspath(os.fspath(plan_dir))
    exe = find_cli(cli)
    ids = shard_ids(plan_dir)
    futures = client.map(
        run_shard,
        [plan_dir] * len(ids),
        ids,
        cli=exe,
        threads=threads,
        pure=False,
        retries=retries,
    )
    client.gather(futures)
    return ids
