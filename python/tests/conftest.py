"""Shared fixtures: the repository root and the `mothnav` CLI binary to compare with."""

import os
import shutil
import subprocess
from pathlib import Path

import pyarrow.csv as pacsv
import pytest

ROOT = Path(__file__).resolve().parents[2]

# A 5 s warm-up carries the puffs about 1.25 m downwind, so the release is at 0.6 m, inside the
# plume, where the 3 s flights detect odor and both surge and cast (at the default 2 m they would
# only wait, leaving the EER nothing to measure).
INSIDE_PLUME = (
    "[puffs]\nwarmup = 5.0\n\n"
    "[flight]\ntime_limit = 3.0\nflights_per_plume = 2\nrelease = [0.6, 0.0, 0.0]\n"
)


@pytest.fixture(scope="session")
def cli() -> Path:
    """The CLI: $MOTHNAV_CLI, else target/{debug,release}/mothnav, else built with cargo."""
    env = os.environ.get("MOTHNAV_CLI")
    if env:
        return Path(env)
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    for profile in ("debug", "release"):
        exe = target / profile / "mothnav"
        if exe.is_file():
            return exe
    if shutil.which("cargo") is None:
        pytest.fail("no mothnav CLI found: set MOTHNAV_CLI or build it with `cargo build`")
    subprocess.run(["cargo", "build", "--bin", "mothnav"], cwd=ROOT, check=True)
    return target / "debug" / "mothnav"


@pytest.fixture(scope="session")
def golden() -> Path:
    return ROOT / "tests" / "golden"


def read_cli_csv(path: Path):
    """A CSV file the CLI wrote, as a pyarrow table: plain CSV, the header on line 1."""
    assert not path.read_bytes().startswith(b"#"), f"{path} starts with a comment line"
    return pacsv.read_csv(path)
