#!/usr/bin/env bash
# Runs the test suite with every requirement at its lower bound in pyproject.toml.
#
# Usage: scripts/lowest_versions.sh [PYTEST_ARGS...]     (default: -m "not server")
#
# In a new temporary folder: a copy of this tree (its tracked files and untracked ones that git
# does not ignore, so later edits do not reach a running check), a virtual environment made by
# $PYTHON (default python3; use the lowest Python that requires-python allows), and there
# `pip install -e ".[test,pettingzoo,docs]"` with each of those requirements, the build backend's
# too, pinned to its `>=` bound: the pins are read from pyproject.toml, not kept here. Only
# the direct requirements are pinned; pip picks their own dependencies. The extras `video`
# and `ray` are left out, so their tests skip, as in .ci/run. The server tests are
# deselected by default: they need the real soccer server (server/build.sh).
# Prints the pinned versions and pytest's summary; exits with pytest's status. KEEP=1 keeps
# the folder (its path is printed).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
python=${PYTHON:-python3}
extras=test,pettingzoo,docs
work=$(mktemp -d "${TMPDIR:-/tmp}/keepaway-lowest.XXXXXX")
if [[ "${KEEP:-}" == 1 ]]; then
  echo "keeping $work"
else
  trap 'rm -rf "$work"' EXIT
fi

mkdir "$work/src"
git -C "$root" ls-files -z --cached --others --exclude-standard \
  | tar -C "$root" --null --files-from=- --ignore-failed-read -cf - | tar -xf - -C "$work/src"

# Each requirement's `>=` bound as `name==version`, from [project] and [build-system].
"$python" - "$work/src/pyproject.toml" "$extras" >"$work/constraints.txt" <<'EOF'
import re
import sys
import tomllib

with open(sys.argv[1], "rb") as f:
  pyproject = tomllib.load(f)
project = pyproject["project"]
requirements = (pyproject["build-system"]["requires"] + project["dependencies"]
                + [r for extra in sys.argv[2].split(",")
                   for r in project["optional-dependencies"][extra]])
for requirement in requirements:
  match = re.fullmatch(r"\s*([A-Za-z0-9][A-Za-z0-9._-]*)\s*(?:\[[^]]*\])?([^;]*)(?:;.*)?",
                       requirement)
  lows = re.findall(r">=\s*([^,\s]+)", match[2]) if match else []
  if len(lows) != 1:
    sys.exit(f"pyproject.toml: {requirement!r} has no single >= lower bound to pin")
  print(f"{match[1]}=={lows[0]}")
EOF
echo "pins (from pyproject.toml):"
sed 's/^/  /' "$work/constraints.txt"

"$python" -m venv "$work/venv"
pip=("$work/venv/bin/python" -m pip --disable-pip-version-check)
# The build backend at its bound too, so the build itself is checked at the lowest version.
mapfile -t build < <("$python" -c "import sys, tomllib
print(*tomllib.load(open(sys.argv[1], 'rb'))['build-system']['requires'], sep='\n')" \
  "$work/src/pyproject.toml")
"${pip[@]}" install -q -c "$work/constraints.txt" "${build[@]}"
"${pip[@]}" install -q -c "$work/constraints.txt" --no-build-isolation -e "$work/src[$extras]"
echo "installed:"
"${pip[@]}" freeze --exclude-editable | sed 's/^/  /'

if [[ $# -eq 0 ]]; then
  set -- -m "not server"
fi
cd "$work/src"
# A kernel cache of its own: these numba and numpy versions compile apart anyway, and the
# user's cache stays as it was.
KEEPAWAY_MJ_CACHE_DIR="$work/kernels" "$work/venv/bin/python" -m pytest "$@"
