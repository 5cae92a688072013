"""Shared fixtures: the `landfish` CLI binary the package is checked against,
and validators of the JSON Schemas in docs/schemas.

`cargo xtask test` sets LANDFISH_BIN to the release binary it built; run by
hand, the tests look for it in the workspace's target/release.
"""

import json
import os
import pathlib
import subprocess

import pytest
from jsonschema import Draft202012Validator
from referencing import Registry, Resource

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCHEMAS = ROOT / "docs/schemas"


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


def load_schemas() -> dict:
    """Every schema of docs/schemas, by file name."""
    return {p.name: json.loads(p.read_text(encoding="utf-8")) for p in sorted(SCHEMAS.glob("*.schema.json"))}


@pytest.fixture(scope="session")
def schema_validator():
    """schema_validator(file name) -> a Draft 2020-12 validator resolving
    references among all the schemas."""
    schemas = load_schemas()
    registry = Registry().with_resources((s["$id"], Resource.from_contents(s)) for s in schemas.values())

    def make(name: str):
        return Draft202012Validator(schemas[name], registry=registry, format_checker=Draft202012Validator.FORMAT_CHECKER)

    return make
