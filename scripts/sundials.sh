#!/usr/bin/env bash
# Builds SUNDIALS with optimization from Debian's own source package, into a
# cache that later builds reuse (docs/simulator.md, "SUNDIALS").
#
# Debian's libsundials-dev is compiled without optimization (its
# debian/rules passes -DCMAKE_C_FLAGS=-fcommon, which replaces the
# distribution's -O2). This script fetches the source package of the same
# version as the installed binary package (its patches applied by
# dpkg-source), through a private apt sources list and lists directory in
# the cache derived from the machine's own apt sources, so /etc/apt is not
# changed and no host is written in the repository; then configures only
# what blockwork uses (CVODE, ARKODE, the serial vector, the dense, band
# and KLU solvers) at -O2 -fPIC, without -march, -ffast-math or FP
# contraction, and installs it into the cache.
#
#   scripts/sundials.sh            prints the install prefix (builds it when missing)
#   BLOCKWORK_CACHE=DIR            the cache (default: ~/.cache/blockwork)
#
# Idempotent: a finished install (its stamp file) is reused.
set -euo pipefail
version=$(dpkg-query -W -f='${Version}' libsundials-dev)
upstream=${version#*:}; upstream=${upstream%%+*}; upstream=${upstream%%-*}
cache=${BLOCKWORK_CACHE:-$HOME/.cache/blockwork}
root="$cache/sundials-$version-O2"  # the build flags in the name: a change makes a new cache entry
prefix="$root/install"
if [ -f "$prefix/.blockwork-complete" ]; then
  echo "$prefix"
  exit 0
fi
mkdir -p "$root"
apt_dir="$root/apt"
rm -rf "$apt_dir" "$root/src"
mkdir -p "$apt_dir/sources.list.d" "$apt_dir/lists/partial" "$root/src"

# deb-src entries with the machine's own URIs, suites and components.
{
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    sed -e 's/^Types:.*\bdeb\b.*/Types: deb-src/' "$f"
    echo
  done
} > "$apt_dir/sources.list.d/blockwork-src.sources"
if [ -f /etc/apt/sources.list ]; then
  sed -n -e 's/^[[:space:]]*deb[[:space:]]/deb-src /p' /etc/apt/sources.list > "$apt_dir/sources.list.d/blockwork-src.list"
fi
apt_opts=(-o "Dir::Etc::SourceList=/dev/null" -o "Dir::Etc::SourceParts=$apt_dir/sources.list.d"
          -o "Dir::State::Lists=$apt_dir/lists" -o "Debug::NoLocking=1")
echo "sundials.sh: fetching the source of sundials $version (Debian's source package)" >&2
apt-get "${apt_opts[@]}" -qq update
(cd "$root/src" && apt-get "${apt_opts[@]}" -qq source "sundials=$version" >&2)
srcdir=$(find "$root/src" -mindepth 1 -maxdepth 1 -type d -name 'sundials-*' | head -1)
[ -n "$srcdir" ] || { echo "sundials.sh: no source tree after apt-get source" >&2; exit 1; }

echo "sundials.sh: building sundials $upstream at -O2 into $prefix" >&2
cmake -S "$srcdir" -B "$root/build" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_C_FLAGS_RELEASE="-O2 -DNDEBUG" -DCMAKE_C_FLAGS="-fPIC -ffp-contract=off -fcommon" \
      -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_INSTALL_LIBDIR=lib \
      -DBUILD_SHARED_LIBS=OFF -DBUILD_STATIC_LIBS=ON \
      -DBUILD_CVODE=ON -DBUILD_ARKODE=ON -DBUILD_CVODES=OFF -DBUILD_IDA=OFF -DBUILD_IDAS=OFF -DBUILD_KINSOL=OFF \
      -DBUILD_FORTRAN_MODULE_INTERFACE=OFF -DEXAMPLES_ENABLE_C=OFF -DEXAMPLES_INSTALL=OFF \
      -DENABLE_KLU=ON -DKLU_INCLUDE_DIR=/usr/include/suitesparse -DKLU_LIBRARY_DIR=/usr/lib/x86_64-linux-gnu \
      > "$root/configure.log" 2>&1 || { tail -30 "$root/configure.log" >&2; exit 1; }
cmake --build "$root/build" -j2 > "$root/build.log" 2>&1 || { tail -30 "$root/build.log" >&2; exit 1; }
cmake --install "$root/build" > "$root/install.log" 2>&1
touch "$prefix/.blockwork-complete"
echo "$prefix"
