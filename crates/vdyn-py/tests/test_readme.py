"""The README's Python examples run as written (from a directory holding the repository's
examples, so that relative paths in them resolve and the files they write land in a scratch
directory)."""
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


def python_blocks():
    text = (ROOT / "README.md").read_text()
    section = text.split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", section, flags=re.S)


def test_the_readme_has_python_examples():
    blocks = python_blocks()
    assert len(blocks) >= 3 and any("vdyn.simulate(" in b for b in blocks)
    assert any("vdyn.sweep(" in b and "vdyn.Scenario" in b for b in blocks)


@pytest.mark.parametrize("index", range(len(python_blocks())))
def test_a_readme_python_example_runs_as_written(index, tmp_path, monkeypatch, capsys):
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    monkeypatch.chdir(tmp_path)
    code = python_blocks()[index]
    exec(compile(code, f"README.md python example {index + 1}", "exec"), {"__name__": "__readme__"})
    out = capsys.readouterr().out
    assert out.strip(), "the example prints its results"
    if 'to_csv("step-steer.csv")' in code:
        assert (tmp_path / "step-steer.csv").read_text().startswith("# vdyn run 1\n")
