"""The expert files that a script writes are what the script writes."""

import subprocess
import sys


def test_pendulum_expert_bases_are_the_generators_output(repo, tmp_path):
    subprocess.run(
        [sys.executable, str(repo / "experiments/pendulum-experts.py"), str(tmp_path)], check=True
    )
    for name in ("pendulum.rules", "second/pendulum.rules", "reversed/pendulum.rules"):
        written = (tmp_path / name).read_text()
        shipped = (repo / "experts/gym" / name).read_text()
        assert written == shipped, f"experts/gym/{name} differs from experiments/pendulum-experts.py's output"
        assert sum(line.startswith("if ") for line in written.splitlines()) > 50


def test_acrobot_expert_bases_are_the_generators_output(repo, tmp_path):
    subprocess.run(
        [sys.executable, str(repo / "experiments/acrobot-controller.py"), "--experts", str(tmp_path)], check=True
    )
    for name in ("acrobot.rules", "second/acrobot.rules", "reversed/acrobot.rules"):
        written = (tmp_path / name).read_text()
        shipped = (repo / "experts/gym" / name).read_text()
        assert written == shipped, f"experts/gym/{name} differs from experiments/acrobot-controller.py's output"
        assert sum(line.startswith("if ") for line in written.splitlines()) > 150


def test_cart_pole_expert_bases_are_the_generators_output(repo, tmp_path):
    subprocess.run([sys.executable, str(repo / "experiments/cart-pole-experts.py"), str(tmp_path)], check=True)
    for name in ("cart-pole.rules", "reversed/cart-pole.rules"):
        written = (tmp_path / name).read_text()
        shipped = (repo / "experts/gym" / name).read_text()
        assert written == shipped, f"experts/gym/{name} differs from experiments/cart-pole-experts.py's output"
        assert sum(line.startswith("if ") for line in written.splitlines()) == 222
