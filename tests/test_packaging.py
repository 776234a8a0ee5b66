"""The package as pip builds it: the wheel, sdist and editable wheel that this tree's backend makes.

They are built as pip builds them, through the PEP 517 hooks of the backend that
pyproject.toml's [build-system] names (flit_core, which the `test` extra installs), in a
subprocess, into a temporary folder. The tree must be left as it was, and the wheel must hold
the package whole (its data files and py.typed too), the licence, and nothing else.
"""

import email.parser
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tarfile
import tomllib
import zipfile

import pytest

import keepaway_mj

ROOT = pathlib.Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "keepaway_mj"
PYPROJECT = ROOT / "pyproject.toml"
HOOKS = ("build_wheel", "build_sdist", "build_editable")
# A backend may print, and may change sys.argv (setuptools does): the names are the last line.
BUILD = """
import importlib, json, pathlib, sys
out, backend, hooks = sys.argv[1], importlib.import_module(sys.argv[2]), sys.argv[3:]
names = {}
for hook in hooks:
  pathlib.Path(out, hook).mkdir()
  names[hook] = getattr(backend, hook)(str(pathlib.Path(out, hook)))
print(json.dumps(names))
"""


def pyproject() -> dict:
  return tomllib.loads(PYPROJECT.read_text())


def snapshot(root: pathlib.Path) -> dict:
  """Every folder and file under root, each file's size and mtime, less .git, virtual
  environments and bytecode, which no build touches."""
  found = {}
  for folder, dirs, files in os.walk(root):
    dirs[:] = [d for d in dirs if d not in (".git", "__pycache__")
               and not pathlib.Path(folder, d, "pyvenv.cfg").exists()]
    for name in dirs:
      found[str(pathlib.Path(folder, name).relative_to(root))] = "folder"
    for name in files:
      if not name.endswith(".pyc"):
        path = pathlib.Path(folder, name)
        stat = path.lstat()
        found[str(path.relative_to(root))] = (stat.st_size, stat.st_mtime_ns)
  return found


def package_files() -> set:
  """The package's files in the tree, as the wheel names them."""
  return {str(path.relative_to(ROOT)) for path in PACKAGE.rglob("*")
          if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc"}


@pytest.fixture(scope="module")
def built(tmp_path_factory):
  """The tree's snapshots before and after the three builds, and the files they made."""
  if not PYPROJECT.is_file():
    pytest.skip("no pyproject.toml beside the package: not a source checkout")
  system = pyproject()["build-system"]
  pytest.importorskip(system["build-backend"], reason="the build backend is not installed "
                      "(the `test` extra installs it)")
  from importlib import metadata
  from packaging.requirements import Requirement
  for requirement in map(Requirement, system["requires"]):
    try:
      have = metadata.version(requirement.name)
    except metadata.PackageNotFoundError:
      have = "(no metadata)"
    if have not in requirement.specifier:
      pytest.skip(f"the installed {requirement.name} {have} is not the build's {requirement}")
  out = tmp_path_factory.mktemp("built")
  before = snapshot(ROOT)
  result = subprocess.run([sys.executable, "-c", BUILD, str(out), system["build-backend"],
                           *HOOKS], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
  after = snapshot(ROOT)
  assert result.returncode == 0, result.stderr
  names = json.loads(result.stdout.splitlines()[-1])
  return before, after, {hook: out / hook / names[hook] for hook in HOOKS}


def test_building_leaves_the_tree_as_it_was(built):
  before, after, _ = built
  assert sorted(set(after) - set(before)) == [], "the build made these"
  assert sorted(set(before) - set(after)) == [], "the build removed these"
  assert sorted(p for p in before if before[p] != after.get(p, before[p])) == [], \
      "the build changed these"


def test_the_wheel_holds_the_package_whole_and_nothing_else(built):
  names = set(zipfile.ZipFile(built[2]["build_wheel"]).namelist())
  version = pyproject()["project"]["version"]
  info = f"keepaway_mj-{version}.dist-info/"
  assert {n for n in names if not n.startswith(info)} == package_files()
  data = {n for n in package_files() if not n.endswith(".py")}
  assert {"keepaway_mj/py.typed"} < data      # and at least one data file (XML, JSON)
  assert f"{info}licenses/LICENSE" in names


def test_the_wheels_metadata_is_this_trees(built):
  wheel = zipfile.ZipFile(built[2]["build_wheel"])
  project = pyproject()["project"]
  info = f"keepaway_mj-{project['version']}.dist-info/"
  meta = email.parser.Parser().parsestr(wheel.read(info + "METADATA").decode())
  assert meta["Name"] == project["name"]
  assert meta["Version"] == project["version"] == keepaway_mj.__version__
  assert meta["License-Expression"] == project["license"]
  assert meta["Requires-Python"] == project["requires-python"]
  assert wheel.read(info + "licenses/LICENSE") == (ROOT / "LICENSE").read_bytes()
  scripts = wheel.read(info + "entry_points.txt").decode()
  for name, target in project["scripts"].items():
    assert f"{name}={target}" in scripts.replace(" ", "")


def test_the_licence_is_the_apache_license_2_0_as_the_metadata_says():
  text = (ROOT / "LICENSE").read_text()
  assert pyproject()["project"]["license"] == "Apache-2.0"
  head = [line.strip() for line in text.splitlines()[:4]]
  assert head == ["", "Apache License", "Version 2.0, January 2004",
                  "http://www.apache.org/licenses/"]
  assert text.rstrip().endswith("limitations under the License.")
  assert "END OF TERMS AND CONDITIONS" in text


def test_the_sdist_builds_the_same_package(built):
  with tarfile.open(built[2]["build_sdist"]) as sdist:
    names = {n.split("/", 1)[1] for n in sdist.getnames() if "/" in n}
  assert {"pyproject.toml", "LICENSE", "README.md"} | package_files() <= names
  assert not {n for n in names if n.split("/")[0] in (".venv", "results", "build", "dist")}


def test_the_editable_wheel_points_at_this_tree(built):
  wheel = zipfile.ZipFile(built[2]["build_editable"])
  pth = [n for n in wheel.namelist() if n.endswith(".pth")]
  assert len(pth) == 1
  assert pathlib.Path(wheel.read(pth[0]).decode().strip()).resolve() == ROOT
  assert not [n for n in wheel.namelist() if n.startswith("keepaway_mj/")]


def test_the_test_extra_installs_the_build_backend():
  """So the builds above run wherever the tests are installed."""
  config = pyproject()
  assert set(config["build-system"]["requires"]) <= set(
      config["project"]["optional-dependencies"]["test"])


@pytest.mark.parametrize("installed", [True, False])
def test_the_version_of_a_package_folder_outside_a_checkout(tmp_path, installed):
  """Without pyproject.toml beside it, the version is the installed metadata's, else 0+unknown."""
  if not PYPROJECT.is_file():
    pytest.skip("no pyproject.toml beside the package: not a source checkout")
  shutil.copytree(PACKAGE, tmp_path / "keepaway_mj",
                  ignore=shutil.ignore_patterns("__pycache__"))
  code = f"""
from importlib import metadata
try:
  installed = metadata.version("keepaway-mj")
except metadata.PackageNotFoundError:
  installed = "none"
if not {installed}:
  def gone(name):
    raise metadata.PackageNotFoundError(name)
  metadata.version = gone
import keepaway_mj
print(keepaway_mj.__file__, keepaway_mj.__version__, installed)
"""
  result = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                          text=True, timeout=120,
                          env={**os.environ, "PYTHONPATH": str(tmp_path)})
  assert result.returncode == 0, result.stderr
  where, version, metadata_version = result.stdout.split()
  assert pathlib.Path(where).parent == tmp_path / "keepaway_mj"
  if installed and metadata_version == "none":
    pytest.skip("keepaway-mj is not installed here")
  assert version == (metadata_version if installed else "0+unknown")
