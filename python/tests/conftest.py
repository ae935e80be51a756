import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture
def repo() -> pathlib.Path:
    """The repository's root (expert files, the release binary)."""
    return ROOT


@pytest.fixture
def hfriq_binary() -> str:
    """The CLI: `HFRIQ_BIN`, which the test script sets to the build `cargo test` made, or
    else a build in target/."""
    if os.environ.get("HFRIQ_BIN"):
        return os.environ["HFRIQ_BIN"]
    for profile in ("debug", "release"):
        path = ROOT / "target" / profile / "hfriq"
        if path.exists():
            return str(path)
    pytest.skip("the hfriq binary is not built")


def pytest_configure(config):
    os.environ.setdefault("RAY_DISABLE_USAGE_STATS", "1")
