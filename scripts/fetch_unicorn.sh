#!/usr/bin/env bash
# Fetches Debian trixie's binary packages of libunicorn 2.1 (libunicorn2t64, libunicorn-dev) into a project-local
# prefix, .deps/unicorn/, which CMake uses by default (vp/CMakeLists.txt). bookworm's libunicorn 2.0.1 takes a slow
# path on every guest store; 2.1 does not (docs/vp.md "libunicorn"). The packages depend only on libc6 >= 2.34.
#
# The system's apt configuration is not touched: apt runs with a private sources list, state and cache under
# .deps/apt/, from the same archive the system's apt uses, and checks the Release file against the Debian archive
# keyring and every package against the hashes it lists. No root needed. Safe to run again: it does nothing when
# the prefix holds the packages already. Nothing is built from source.
set -euo pipefail
usage() {
  cat <<'EOF'
usage: scripts/fetch_unicorn.sh [--prefix DIR] [--force] [--suite SUITE]
Fetches libunicorn >= 2.1 (Debian trixie's binary packages) into DIR (default: .deps/unicorn in the source tree),
verified by apt against the Debian archive keyring. CMake uses that prefix by default; without it, the build falls
back to the system's libunicorn-dev with a warning. ADAS_UNICORN=system skips this script.
  --prefix DIR   where to unpack (include/, lib/, VERSION)
  --force        fetch again even when DIR holds the packages
  --suite SUITE  the Debian suite to take them from (default: trixie)
EOF
}
root=$(cd "$(dirname "$0")/.." && pwd)
prefix="$root/.deps/unicorn"
suite=trixie
force=0
while [ $# -gt 0 ]; do
  case "$1" in
    --help|-h) usage; exit 0 ;;
    --prefix) prefix=$(realpath -m "$2"); shift 2 ;;
    --suite) suite=$2; shift 2 ;;
    --force) force=1; shift ;;
    *) echo "fetch_unicorn: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
packages=(libunicorn2t64 libunicorn-dev)
keyring=/usr/share/keyrings/debian-archive-keyring.gpg

if [ "${ADAS_UNICORN:-}" = system ]; then
  echo "fetch_unicorn: ADAS_UNICORN=system: using the system's libunicorn"
  exit 0
fi
if [ "$force" = 0 ] && [ -f "$prefix/VERSION" ] && [ -f "$prefix/include/unicorn/unicorn.h" ] \
   && [ -e "$prefix/lib/libunicorn.so" ]; then
  echo "fetch_unicorn: libunicorn $(cat "$prefix/VERSION") in $prefix"
  exit 0
fi
[ -r "$keyring" ] || { echo "fetch_unicorn: $keyring is missing (package debian-archive-keyring)" >&2; exit 1; }

# The archive the system's apt uses for Debian's main suite (a mirror or a proxy stays in use).
archive=$(apt-get indextargets --format '$(REPO_URI) $(RELEASE) $(IDENTIFIER)' 2>/dev/null \
          | awk '$3 == "Packages" && $2 !~ /-(security|updates|backports)$/ && $1 !~ /security/ { print $1; exit }')
archive=${archive:-http://deb.debian.org/debian/}

arch=$(dpkg --print-architecture)
work="$root/.deps/apt"
rm -rf "$work"
mkdir -p "$work/etc/sources.list.d" "$work/etc/preferences.d" "$work/state/lists/partial" \
         "$work/cache/archives/partial" "$work/debs"
echo "deb [arch=$arch signed-by=$keyring] $archive $suite main" > "$work/etc/sources.list"
apt_opts=(
  -o "Dir::Etc::SourceList=$work/etc/sources.list" -o "Dir::Etc::SourceParts=$work/etc/sources.list.d"
  -o "Dir::Etc::Preferences=$work/etc/preferences" -o "Dir::Etc::PreferencesParts=$work/etc/preferences.d"
  -o "Dir::State=$work/state" -o "Dir::State::status=/var/lib/dpkg/status" -o "Dir::Cache=$work/cache"
  -o "APT::Architecture=$arch" -o "APT::Architectures=$arch" -o Debug::NoLocking=1 -o Acquire::Languages=none
)
# As root, apt downloads as the user _apt, which cannot write into a private directory owned by root.
if [ "$(id -u)" -eq 0 ]; then
  apt_opts+=(-o APT::Sandbox::User=root)
fi
echo "fetch_unicorn: ${packages[*]} from $archive $suite (private apt state in $work)"
if ! apt-get "${apt_opts[@]}" -q update >"$work/update.log" 2>&1; then
  echo "fetch_unicorn: apt-get update of $archive $suite failed:" >&2
  sed 's/^/  /' "$work/update.log" >&2
  exit 1
fi
(cd "$work/debs" && apt-get "${apt_opts[@]}" -q download "${packages[@]}") >"$work/download.log" 2>&1 || {
  echo "fetch_unicorn: apt-get download ${packages[*]} failed:" >&2
  sed 's/^/  /' "$work/download.log" >&2
  exit 1
}

staging="$work/root"
mkdir -p "$staging"
version=""
for p in "${packages[@]}"; do
  deb=$(ls "$work/debs/${p}_"*.deb)
  dpkg-deb -x "$deb" "$staging"
  v=$(dpkg-deb -f "$deb" Version)
  version=${version:-$v}
done
multiarch=$(dpkg-architecture -qDEB_HOST_MULTIARCH 2>/dev/null || gcc -print-multiarch)
header="$staging/usr/include/unicorn/unicorn.h"
[ -f "$header" ] && [ -e "$staging/usr/lib/$multiarch/libunicorn.so" ] \
  || { echo "fetch_unicorn: the packages hold no include/unicorn/unicorn.h and lib/$multiarch/libunicorn.so" >&2; exit 1; }

rm -rf "$prefix.new"
mkdir -p "$prefix.new/lib"
cp -a "$staging/usr/include" "$prefix.new/include"
cp -a "$staging/usr/lib/$multiarch/." "$prefix.new/lib/"
rm -rf "$prefix.new/lib/pkgconfig"   # its paths name /usr; CMake finds the prefix itself
mkdir -p "$prefix.new/share/doc"
cp -a "$staging/usr/share/doc/." "$prefix.new/share/doc/" 2>/dev/null || true   # copyright files
echo "$version" > "$prefix.new/VERSION"
{
  echo "archive: $archive $suite main, Release checked against $keyring"
  (cd "$work/debs" && sha256sum ./*.deb)
} > "$prefix.new/SOURCE"
rm -rf "$prefix"
mv "$prefix.new" "$prefix"
rm -rf "$work"
echo "fetch_unicorn: libunicorn $version in $prefix"
