"""The expert files that a script writes are what the script writes."""

import subprocess
import sys


def generated_bases(repo, tmp_path, script, args, names):
    """Run `experiments/<script>` with `args` and `tmp_path` as its output, check that each
    of `names` it writes is the file shipped in experts/gym/, and return their texts."""
    subprocess.run([sys.executable, str(repo / "experiments" / script), *args, str(tmp_path)], check=True)
    texts = {}
    for name in names:
        written = (tmp_path / name).read_text()
        shipped = (repo / "experts/gym" / name).read_text()
        assert written == shipped, f"experts/gym/{name} differs from experiments/{script}'s output"
        texts[name] = written
    return texts


def rule_count(text):
    return sum(line.startswith("if ") for line in text.splitlines())


def test_pendulum_expert_bases_are_the_generators_output(repo, tmp_path):
    names = ("pendulum.rules", "second/pendulum.rules", "reversed/pendulum.rules")
    for text in generated_bases(repo, tmp_path, "pendulum-experts.py", [], names).values():
        assert rule_count(text) > 50


def test_acrobot_expert_bases_are_the_generators_output(repo, tmp_path):
    names = ("acrobot.rules", "second/acrobot.rules", "reversed/acrobot.rules")
    for text in generated_bases(repo, tmp_path, "acrobot-controller.py", ["--experts"], names).values():
        assert rule_count(text) > 150


def test_cart_pole_expert_bases_are_the_generators_output(repo, tmp_path):
    names = ("cart-pole.rules", "reversed/cart-pole.rules")
    for text in generated_bases(repo, tmp_path, "cart-pole-experts.py", [], names).values():
        assert rule_count(text) == 222
