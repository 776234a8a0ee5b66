"""The README and docs/: generated parts current, links that resolve, commands that parse,
code that runs, and the site that builds in strict mode."""

import importlib.util
import pathlib
import re
import shlex
import subprocess
import sys

import pytest

from keepaway_mj import cli, tasks

ROOT = pathlib.Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
DOCS = [README, *sorted((ROOT / "docs").rglob("*.md"))]
sys.path.insert(0, str(ROOT / "scripts"))
import make_docs  # noqa: E402


def test_generated_docs_match_their_sources():
  stale = [str(path.relative_to(ROOT)) for path, text in make_docs.pages().items()
           if path.read_text() != text]
  assert not stale, f"run python scripts/make_docs.py: {stale}"


def test_the_task_card_names_every_task():
  card = (ROOT / "docs" / "envs" / "task.md").read_text()
  assert set(re.findall(r"^\| `(keepaway_\w+)` \|", card, re.M)) == set(tasks.TASKS)


def test_the_readme_is_a_guide_not_a_notebook():
  assert len(README.read_text().splitlines()) <= 300


def test_the_readmes_links_resolve():
  text = README.read_text()
  anchors = {re.sub(r"[^\w\- ]", "", h.lower()).strip().replace(" ", "-")
             for h in re.findall(r"^#+ (.+)$", text, re.M)}
  for target in re.findall(r"\]\(([^)\s]+)\)", text):
    if target.startswith(("http://", "https://")):
      continue
    if target.startswith("#"):
      assert target[1:] in anchors, target
    else:
      assert (ROOT / target.split("#")[0]).exists(), target


def command_lines():
  """Every `python train.py ...` or `keepaway-mj ...` line in a bash block of the docs."""
  for path in DOCS:
    for block in re.findall(r"```bash\n(.*?)```", path.read_text(), re.S):
      for line in block.replace("\\\n", " ").splitlines():
        line = line.split(" #")[0].strip()
        words = shlex.split(line) if line else []
        for start in ("train.py", "keepaway-mj"):
          if start in words:
            yield path.relative_to(ROOT), words[words.index(start) + 1:]


LINES = sorted({(str(p), tuple(w)) for p, w in command_lines()})


def test_the_docs_show_commands():
  assert len(LINES) > 30


@pytest.mark.parametrize("page,words", LINES, ids=[" ".join(w)[:60] for _, w in LINES])
def test_every_command_in_the_docs_parses(page, words):
  # Optional parts written [--flag a|b] are dropped: the rest must be a valid command line.
  words = [w for w in " ".join(words).split() if not (w.startswith("[") or w.endswith("]"))]
  name, config = cli.parse(words)
  assert name in cli.EXPERIMENTS


def python_blocks(kind: str):
  """(page, marker's argument, code) of the python blocks marked `kind` ("" for unmarked).

  `<!-- test: name -->` blocks are tests/test_interfaces'; `<!-- excerpt: path -->` blocks
  quote a source file, with `...` for what they leave out.
  """
  for path in DOCS:
    for marker, arg, code in re.findall(r"(?:<!-- (\w+): (\S+) -->\n)?```python\n(.*?)```",
                                        path.read_text(), re.S):
      if marker == kind:
        yield str(path.relative_to(ROOT)), arg, code


BLOCKS = [(page, code) for page, _, code in python_blocks("")]
EXCERPTS = list(python_blocks("excerpt"))


@pytest.mark.parametrize("page,source,code", EXCERPTS, ids=[p for p, _, _ in EXCERPTS])
def test_every_excerpt_in_the_docs_is_in_its_source(page, source, code):
  lines = {line.strip() for line in (ROOT / source).read_text().splitlines()}
  for line in code.splitlines():
    line = line.split("  #")[0].strip()
    if line and line != "...":
      assert line in lines, f"{page} quotes a line {source} lacks: {line}"


@pytest.mark.parametrize("page,code", BLOCKS, ids=[p for p, _ in BLOCKS])
def test_every_other_python_block_in_the_docs_runs(page, code, tmp_path):
  run = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                       timeout=600, env={"PYTHONPATH": str(ROOT), "MUJOCO_GL": "disable",
                                         "PATH": "/usr/bin:/bin"})
  assert run.returncode == 0, f"{page}:\n{run.stderr[-3000:]}"


def test_the_docs_site_builds_in_strict_mode(tmp_path):
  if importlib.util.find_spec("mkdocs") is None:
    pytest.skip('mkdocs is not installed (pip install -e ".[docs]")')
  run = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir",
                        str(tmp_path / "site")], cwd=ROOT, capture_output=True, text=True,
                       timeout=300)
  assert run.returncode == 0, run.stderr[-3000:]
