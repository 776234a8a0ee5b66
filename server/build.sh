#!/usr/bin/env bash
# Builds the real soccer server (rcssserver 19.0.0) and the keepaway framework's player
# (keepaway_player) from their source tarballs, with this folder's patches, into a cache
# folder outside the clone.  Neither program's code enters the repository.
#
#   server/build.sh [SOURCE_DIR]     build (or find) the binaries; prints where they are
#   server/build.sh --where [DIR]    print the bin folder of an existing build, or exit 1
#
# SOURCE_DIR (or $KEEPAWAY_MJ_RCSS_SRC) holds rcssserver-19.0.0.tar.gz and
# keepaway-56acb9e.tar.gz; default ../shared/rcss relative to the repository root.
# The build lands in $KEEPAWAY_MJ_RCSS_CACHE/<key> (default ~/.cache/keepaway-mj/rcss/<key>),
# <key> a hash of the two tarballs, the patches and this recipe's version: the same key is
# built once, and a later call only prints where the binaries are.  The build runs in a
# temporary folder beside it that is renamed into place when complete, so a half-built
# folder is never used.  $JOBS (default 2) sets make's -j.
set -euo pipefail

RECIPE=1                       # raise when the build steps or flags below change
RCSSSERVER_TARBALL=rcssserver-19.0.0.tar.gz
RCSSSERVER_DIR=rcssserver-19.0.0
RCSSSERVER_COMMIT=ce87001
KEEPAWAY_TARBALL=keepaway-56acb9e.tar.gz
KEEPAWAY_DIR=keepaway-56acb9e
KEEPAWAY_COMMIT=56acb9e
PACKAGES=(g++ cmake make flex libfl-dev bison zlib1g-dev libboost-system-dev libboost-filesystem-dev
          libboost-program-options-dev)

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
REPO=$(cd "$HERE/.." && pwd)
PATCH_DIR=$HERE/patches

WHERE=0
if [[ ${1:-} == --where ]]; then WHERE=1; shift; fi
if [[ ${1:-} == -h || ${1:-} == --help ]]; then sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
SRC=${1:-${KEEPAWAY_MJ_RCSS_SRC:-$REPO/../shared/rcss}}
[[ -d $SRC ]] || { echo "build.sh: no source folder $SRC" >&2; exit 2; }
SRC=$(cd "$SRC" && pwd)
for t in "$RCSSSERVER_TARBALL" "$KEEPAWAY_TARBALL"; do
  [[ -f $SRC/$t ]] || { echo "build.sh: $SRC/$t is missing" >&2; exit 2; }
done

sha() { sha256sum "$1" | cut -d' ' -f1; }
PATCHES=()
while IFS= read -r p; do PATCHES+=("$p"); done < <(find "$PATCH_DIR" -maxdepth 1 -name '*.patch' | LC_ALL=C sort)
KEY=$({
  echo "recipe $RECIPE"
  echo "$RCSSSERVER_TARBALL $(sha "$SRC/$RCSSSERVER_TARBALL")"
  echo "$KEEPAWAY_TARBALL $(sha "$SRC/$KEEPAWAY_TARBALL")"
  for p in "${PATCHES[@]}"; do echo "$(basename "$p") $(sha "$p")"; done
} | sha256sum | cut -c1-16)

CACHE=$(realpath -m "${KEEPAWAY_MJ_RCSS_CACHE:-$HOME/.cache/keepaway-mj/rcss}")
case "$CACHE/" in
  "$REPO/"*) echo "build.sh: the cache $CACHE lies inside the clone $REPO; set KEEPAWAY_MJ_RCSS_CACHE elsewhere" >&2; exit 2;;
esac
DEST=$CACHE/$KEY

built() { [[ -f $DEST/build.json && -x $DEST/bin/rcssserver && -x $DEST/bin/keepaway_player ]]; }
report() {
  echo "rcssserver:      $DEST/bin/rcssserver"
  echo "keepaway_player: $DEST/bin/keepaway_player"
  echo "build record:    $DEST/build.json"
  echo "$DEST/bin"
}

if (( WHERE )); then
  if built; then echo "$DEST/bin"; exit 0; fi
  echo "build.sh: not built yet ($DEST); run server/build.sh" >&2; exit 1
fi
if built; then echo "Already built (key $KEY); nothing to do."; report; exit 0; fi

# ---- build packages (Debian) ----
if command -v dpkg-query >/dev/null; then
  missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  if (( ${#missing[@]} )); then
    if [[ $(id -u) == 0 ]] && command -v apt-get >/dev/null; then
      echo "Installing build packages: ${missing[*]}"
      apt-get update
      DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
    else
      echo "build.sh: missing packages ${missing[*]} (not root: not installing; the build may fail)" >&2
    fi
  fi
fi

# One build per key at a time; a second caller waits, then finds it built.
mkdir -p "$CACHE"
exec 9>"$CACHE/.$KEY.lock"
flock 9
if built; then echo "Built meanwhile by another call (key $KEY)."; report; exit 0; fi

TMP=$(mktemp -d "$CACHE/.building-$KEY.XXXXXX")
LOG=$TMP/build.log
FAILED_LOG=$CACHE/.$KEY.failed.log
trap 'echo "build.sh: the build failed; nothing was published" >&2
      cp "$LOG" "$FAILED_LOG" 2>/dev/null && echo "build.sh: its log: $FAILED_LOG" >&2
      rm -rf "$TMP"' EXIT
START=$(date +%s)
echo "Building into $TMP (key $KEY), log $LOG"

mkdir -p "$TMP/src"
tar -xzf "$SRC/$RCSSSERVER_TARBALL" -C "$TMP/src"
tar -xzf "$SRC/$KEEPAWAY_TARBALL" -C "$TMP/src"
for p in "${PATCHES[@]}"; do
  name=$(basename "$p")
  case $name in
    rcssserver-*) tree=$RCSSSERVER_DIR;;
    keepaway-*)   tree=$KEEPAWAY_DIR;;
    *) echo "build.sh: $name: a patch's name must start with rcssserver- or keepaway-" >&2; exit 2;;
  esac
  echo "Applying $name to $tree"
  patch -p1 --forward --batch -d "$TMP/src/$tree" < "$p" >> "$LOG"
done

# rcssserver: its own CMake files, Release (their default); installed into $TMP with an
# $ORIGIN rpath so that bin/rcssserver finds lib/ after the folder is renamed.
JOBS=${JOBS:-2}
echo "rcssserver: cmake, make -j$JOBS (3 to 6 minutes on 2 cores)"
cmake -S "$TMP/src/$RCSSSERVER_DIR" -B "$TMP/build-rcssserver" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$TMP" -DCMAKE_INSTALL_LIBDIR=lib \
  -DCMAKE_INSTALL_RPATH='$ORIGIN/../lib' >> "$LOG" 2>&1 || { tail -30 "$LOG"; exit 1; }
make -C "$TMP/build-rcssserver" -j"$JOBS" >> "$LOG" 2>&1 || { tail -30 "$LOG"; exit 1; }
make -C "$TMP/build-rcssserver" install >> "$LOG" 2>&1 || { tail -30 "$LOG"; exit 1; }
SERVER_SECONDS=$(( $(date +%s) - START ))
CXX_FLAGS=$(grep -E '^CMAKE_CXX_FLAGS(_RELEASE)?:' "$TMP/build-rcssserver/CMakeCache.txt" | cut -d= -f2- | tr '\n' ' ' | sed 's/ *$//')
rm -rf "$TMP/build-rcssserver"

# keepaway_player: the framework's own Makefile, as shipped (-O0 -g -Wall).
echo "keepaway_player: make"
make -C "$TMP/src/$KEEPAWAY_DIR/player" keepaway_player > "$TMP/player-build.log" 2>&1 \
  || { tail -30 "$TMP/player-build.log"; exit 1; }
cat "$TMP/player-build.log" >> "$LOG"
PLAYER_COMPILE=$(grep -m1 -E '^g\+\+ .* -c ' "$TMP/player-build.log" | sed -E 's/ -c -o .*//')
rm "$TMP/player-build.log"
install -m 755 "$TMP/src/$KEEPAWAY_DIR/player/keepaway_player" "$TMP/bin/keepaway_player"
ldd "$TMP/bin/rcssserver" | grep -q 'not found' && { echo "build.sh: rcssserver misses a library" >&2; exit 1; }
SECONDS_ALL=$(( $(date +%s) - START ))

# build.json
export BJ_KEY="$KEY" BJ_RECIPE="$RECIPE" BJ_SRC="$SRC" BJ_SECONDS="$SECONDS_ALL" \
  BJ_SERVER_SECONDS="$SERVER_SECONDS" BJ_JOBS="$JOBS" BJ_CXX_FLAGS="$CXX_FLAGS" \
  BJ_PLAYER_COMPILE="$PLAYER_COMPILE" BJ_CXX="$(g++ --version | head -1)" \
  BJ_CMAKE="$(cmake --version | head -1)" BJ_HOST="$(uname -srm)" \
  BJ_RS_TAR="$RCSSSERVER_TARBALL" BJ_RS_SHA="$(sha "$SRC/$RCSSSERVER_TARBALL")" BJ_RS_COMMIT="$RCSSSERVER_COMMIT" \
  BJ_KA_TAR="$KEEPAWAY_TARBALL" BJ_KA_SHA="$(sha "$SRC/$KEEPAWAY_TARBALL")" BJ_KA_COMMIT="$KEEPAWAY_COMMIT"
BJ_PATCHES="$(for p in "${PATCHES[@]}"; do echo "$(basename "$p") $(sha "$p")"; done)" \
python3 - "$TMP/build.json" <<'EOF'
import datetime, json, os, sys
e = {k: " ".join(v.split()) if k != "BJ_PATCHES" else v for k, v in os.environ.items()}
record = {
    "key": e["BJ_KEY"], "recipe": int(e["BJ_RECIPE"]),
    "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
    "host": e["BJ_HOST"], "compiler": e["BJ_CXX"], "cmake": e["BJ_CMAKE"],
    "build_seconds": int(e["BJ_SECONDS"]), "make_jobs": int(e["BJ_JOBS"]),
    "source_dir": e["BJ_SRC"],
    "rcssserver": {"tarball": e["BJ_RS_TAR"], "sha256": e["BJ_RS_SHA"], "commit": e["BJ_RS_COMMIT"],
                   "version": "19.0.0", "build_type": "Release", "cxx_flags": e["BJ_CXX_FLAGS"],
                   "build_seconds": int(e["BJ_SERVER_SECONDS"]), "binary": "bin/rcssserver"},
    "keepaway": {"tarball": e["BJ_KA_TAR"], "sha256": e["BJ_KA_SHA"], "commit": e["BJ_KA_COMMIT"],
                 "compile": e["BJ_PLAYER_COMPILE"], "binary": "bin/keepaway_player"},
    "patches": [dict(zip(("name", "sha256"), line.split())) for line in e["BJ_PATCHES"].splitlines()],
}
with open(sys.argv[1], "w") as f:
    json.dump(record, f, indent=2)
    f.write("\n")
EOF

chmod 755 "$TMP"
[[ -e $DEST ]] && rm -rf "$DEST"   # an incomplete folder of this key (not ours: no build.json)
mv -T "$TMP" "$DEST"            # rename(2): the folder appears complete or not at all
trap - EXIT
rm -f "$FAILED_LOG"
echo "Built in ${SECONDS_ALL} s (rcssserver ${SERVER_SECONDS} s)."
report
