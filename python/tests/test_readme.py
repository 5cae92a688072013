"""The README's Python example runs as written and plots what it says."""

import pathlib
import re

import pytest

README = pathlib.Path(__file__).resolve().parents[2] / "README.md"


def test_the_readme_example_runs(tmp_path):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    section = README.read_text().split("## From Python", 1)[1]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert blocks, "the README's Python section has no example"
    namespace = {}
    exec(compile(blocks[0], "README.md", "exec"), namespace)
    ax = namespace["ax"]
    labels = [line.get_label() for line in ax.get_lines()]
    assert labels == ["analytic", "rapier", "mujoco"]
    for line in ax.get_lines():
        assert len(line.get_xdata()) == 2001 and max(line.get_ydata()) > 0.1
    namespace["fig"].savefig(tmp_path / "j_lt.png")
