"""The package's layers: no module imports one of a higher layer, at module level or inside a function.

`LAYERS` is the order, bottom first; docs/ARCHITECTURE.md describes each layer.  A module
may import its own layer's package and any lower layer, never a sibling of its own layer
(siblings stay independent) nor a higher one.
"""

import ast
import pathlib

import pytest

PACKAGE = pathlib.Path(__file__).parent.parent / "keepaway_mj"
LAYERS = (
    ("kernels", "headless", "params", "seeding", "registry", "atomic"),
    ("keepaway_mj",),        # the package itself: picks the OpenGL backend, registers the env
    ("constants", "server"),
    ("field",),
    ("tasks",),
    ("skills",),
    ("decisions",),
    ("tilecoding",),
    ("learning",),
    ("records",),
    ("play",),
    ("views",),
    ("configs",),
    ("experiments",),
    ("adapters",),
    ("cli",),
)
RANK = {name: rank for rank, names in enumerate(LAYERS) for name in names}


def modules(root=PACKAGE) -> dict:
  """Every module of the package by dotted name, with its file."""
  found = {}
  for path in sorted(root.rglob("*.py")):
    parts = ("keepaway_mj", *path.relative_to(root).with_suffix("").parts)
    found[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
  return found


def imports(path: pathlib.Path, known) -> set:
  """The package's modules that the file at `path` imports, anywhere in it."""
  out = set()
  for node in ast.walk(ast.parse(path.read_text(), str(path))):
    if isinstance(node, ast.Import):
      out |= {a.name for a in node.names if a.name.split(".")[0] == "keepaway_mj"}
    elif isinstance(node, ast.ImportFrom) and node.level:
      raise AssertionError(f"{path}: a relative import; write it from keepaway_mj")
    elif isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "keepaway_mj":
      # `from keepaway_mj.x import y` imports the module x.y when there is one, else x.
      out |= {f"{node.module}.{a.name}" if f"{node.module}.{a.name}" in known else node.module
              for a in node.names}
  return out


def layer(module: str) -> str:
  """A module's layer: its name just under keepaway_mj (the package itself for keepaway_mj)."""
  parts = module.split(".")
  return parts[1] if len(parts) > 1 else parts[0]


def upward(found: dict) -> list:
  """'importer -> imported' for every import of a higher layer or of a sibling in its own."""
  arrows = []
  for module, path in found.items():
    for imported in sorted(imports(path, found)):
      here, there = layer(module), layer(imported)
      if there != here and RANK[there] >= RANK[here]:
        arrows.append(f"{module} -> {imported}")
  return arrows


def test_every_module_has_a_layer():
  unplaced = sorted({layer(m) for m in modules()} - set(RANK))
  assert not unplaced, f"add these to LAYERS in tests/test_layers.py: {unplaced}"


def test_no_import_climbs_a_layer():
  arrows = upward(modules())
  assert not arrows, "imports of a higher (or sibling) layer:\n" + "\n".join(arrows)


@pytest.mark.parametrize("line, caught", [
    ("from keepaway_mj.experiments import runner", True),     # the old runner's place
    ("  from keepaway_mj import cli", True),                   # inside a function too
    ("from keepaway_mj.records import kwy", False),
])
def test_the_check_catches_a_climbing_import(tmp_path, line, caught):
  """A copy of the package with one import added to views/frames.py."""
  copy = tmp_path / "keepaway_mj"
  for module, path in modules().items():
    target = copy / path.relative_to(PACKAGE)
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(path.read_text())
  frames = copy / "views" / "frames.py"
  body = f"def later():\n{line}\n" if line.startswith(" ") else line + "\n"
  frames.write_text(frames.read_text() + "\n\n" + body)
  arrows = upward(modules(copy))
  assert bool(arrows) == caught, arrows
