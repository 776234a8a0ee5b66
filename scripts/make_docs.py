"""Writes the generated parts of the docs from their one home in the code.

- docs/envs/*.md, the env cards, from the envs' docstrings;
- the README's table of commands, from the command line's subcommands and their help.

`python scripts/make_docs.py` rewrites them; `--check` changes nothing and exits 1, naming
what is stale (tests/test_docs.py runs it).
"""

import argparse
import importlib
import inspect
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
# card file -> the object whose docstring is the card ("module" or "module:attribute").
CARDS = {
    "task.md": "keepaway_mj.tasks",
    "gymnasium.md": "keepaway_mj.adapters.gym_env:KeepawayEnv",
}
NOTE = "<!-- Made by scripts/make_docs.py from the docstring of `{}`: edit that, not this. -->\n\n"
CLI = re.compile(r"(<!-- cli: begin[^\n]*-->\n)(.*?)(<!-- cli: end -->)", re.S)


def card(target: str) -> str:
  """The markdown page of `target`'s docstring: its first line the title."""
  module, _, attribute = target.partition(":")
  obj = importlib.import_module(module)
  if attribute:
    obj = getattr(obj, attribute)
  title, _, body = inspect.getdoc(obj).partition("\n")
  return f"# {title.strip().rstrip('.')}\n\n" + NOTE.format(target) + body.strip() + "\n"


def commands_table() -> str:
  """One row per subcommand of the command line, with its help, in the parser's order."""
  from keepaway_mj import cli
  rows = [f"| `{name}`{' (the default)' if name == cli.DEFAULT_EXPERIMENT else ''} "
          f"| {cli.EXPERIMENTS.label(name)} |" for name in cli.EXPERIMENTS]
  return "| command | what it does |\n|---|---|\n" + "\n".join(rows) + "\n"


def readme(text: str) -> str:
  """`text` (the README) with its commands table made afresh."""
  if not CLI.search(text):
    raise ValueError("README.md has no <!-- cli: begin --> ... <!-- cli: end --> block")
  return CLI.sub(lambda m: m.group(1) + commands_table() + m.group(3), text, count=1)


def pages() -> dict[pathlib.Path, str]:
  """Every generated file and the text it should hold."""
  out = {ROOT / "docs" / "envs" / name: card(target) for name, target in CARDS.items()}
  out[ROOT / "README.md"] = readme((ROOT / "README.md").read_text())
  return out


def main(argv=None) -> int:
  parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
  parser.add_argument("--check", action="store_true", help="only report what is stale")
  args = parser.parse_args(argv)
  stale = [path for path, text in pages().items()
           if not path.exists() or path.read_text() != text]
  if args.check:
    if stale:
      names = ", ".join(str(p.relative_to(ROOT)) for p in stale)
      print(f"stale: {names}; run python scripts/make_docs.py", file=sys.stderr)
    return 1 if stale else 0
  for path, text in pages().items():
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
  return 0


if __name__ == "__main__":
  sys.exit(main())
