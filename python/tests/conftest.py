"""Fixtures: the repository and the CLI binary of the same checkout."""
import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PROBLEMS = sorted((ROOT / "problems").glob("*.yaml"))


def cli_binary():
    """SPHEREDRIVE_BIN (CI passes the test build's), else target/release/spheredrive, built if missing."""
    given = os.environ.get("SPHEREDRIVE_BIN")
    if given:
        path = Path(given)
        return path if path.is_absolute() else ROOT / path
    path = ROOT / "target" / "release" / "spheredrive"
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    return path


@pytest.fixture(scope="session")
def cli():
    binary = cli_binary()

    def run(*args, check=True):
        out = subprocess.run([str(binary), *map(str, args)], capture_output=True, text=True)
        if check and out.returncode != 0:
            raise AssertionError(f"spheredrive {' '.join(map(str, args))}: exit {out.returncode}: {out.stderr}")
        return out

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    def run(*args):
        return json.loads(cli(*args, "--json").stdout)

    return run
