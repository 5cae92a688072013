"""Shared fixtures: the `landfish` CLI binary the package is checked against.

`cargo xtask test` sets LANDFISH_BIN to the release binary it built; run by
hand, the tests look for it in the workspace's target/release.
"""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def landfish_bin() -> pathlib.Path:
    path = pathlib.Path(os.environ.get("LANDFISH_BIN", ROOT / "target/release/landfish"))
    if not path.is_file():
        pytest.fail(f"no landfish binary at {path}: build it with `cargo build --release --bin landfish` or set LANDFISH_BIN")
    return path


@pytest.fixture(scope="session")
def cli(landfish_bin):
    """Runs the CLI with arguments; returns the completed process."""

    def run(*args, check=True):
        done = subprocess.run([str(landfish_bin), *map(str, args)], capture_output=True, text=True)
        if check and done.returncode != 0:
            raise AssertionError(f"landfish {' '.join(map(str, args))} exited {done.returncode}: {done.stderr.strip()}")
        return done

    return run
