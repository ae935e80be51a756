import os
import pathlib
import signal
import threading
import time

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


class Interrupt:
    """Ctrl-C from a timer thread. The stop is timed from the moment the signal was raised,
    not from the timer's start, which a loaded machine may delay; the runs interrupted would
    go on for hours, so a stop within `PROMPT_SECONDS` of the signal is the interrupt's doing."""

    PROMPT_SECONDS = 5.0

    def __init__(self):
        self.raised_at = None
        self.noted = None

    def after(self, seconds, note=None):
        """Raise SIGINT after `seconds`, keeping `note()` as it stood just before."""

        def fire():
            self.noted = note() if note else None
            self.raised_at = time.monotonic()
            signal.raise_signal(signal.SIGINT)

        threading.Timer(seconds, fire).start()

    def assert_prompt(self):
        assert self.raised_at is not None, "stopped before the signal"
        assert time.monotonic() - self.raised_at < self.PROMPT_SECONDS


@pytest.fixture
def interrupt() -> Interrupt:
    return Interrupt()


def pytest_configure(config):
    os.environ.setdefault("RAY_DISABLE_USAGE_STATS", "1")
