#!/usr/bin/env bash
# Usage: .ci/tbb_tsan.sh DIR
# Builds Debian's own oneTBB source (the version of the installed libtbb-dev) with -fsanitize=thread and
# installs it into DIR/install; prints the folder holding its TBBConfig.cmake (for -DTBB_DIR=...).
#
# Why: Debian's libtbb is not instrumented, so ThreadSanitizer cannot see the synchronisation inside it
# (the wait at the end of a parallel_for, a task's join). Memory that TBB hands from one thread to the next
# then looks raced: CI failed three times on such reports (an enumerable_thread_specific destroyed after
# the join; a stack slot of the calling thread reused after a parallel_for). With an instrumented libtbb
# TSan sees every happens-before edge, and a report is a report about g2t.
#
# Needs the Debian source archive (a deb-src entry for bookworm is added when none is configured; root or
# sudo). Exits non-zero when the source cannot be fetched or built. Idempotent: a finished install of the
# same version is reused.
set -euo pipefail
dir=${1:?usage: .ci/tbb_tsan.sh DIR}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
version=$(dpkg-query -W -f='${source:Version}' libtbb-dev)
stamp="$dir/install/.g2t-version"
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$version" ]; then
  echo "$dir/install/lib/cmake/TBB"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
if ! grep -rqs '^Types:.*deb-src' /etc/apt/sources.list.d/ && ! grep -qs '^deb-src' /etc/apt/sources.list; then
  $SUDO tee /etc/apt/sources.list.d/g2t-deb-src.sources > /dev/null <<'EOF'
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb-src
URIs: http://deb.debian.org/debian-security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
  $SUDO apt-get update -qq >&2
fi
src="$dir/src"
rm -rf "$src" "$dir/build" "$dir/install"
mkdir -p "$src"
(cd "$src" && apt-get source -qq --download-only "onetbb=$version" >&2)
tar -xf "$src"/onetbb_*.orig.tar.* -C "$src"
top=$(find "$src" -mindepth 1 -maxdepth 1 -type d | head -n 1)
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache); fi
# TBB_STRICT=OFF: gcc warns that atomic_thread_fence is not supported by TSan, and strict mode makes it an
# error. The allocator is not needed (g2t does not link tbbmalloc).
cmake -S "$top" -B "$dir/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTBB_SANITIZE=thread -DTBB_TEST=OFF \
  -DTBB_EXAMPLES=OFF -DTBB_STRICT=OFF -DTBBMALLOC_BUILD=OFF -DCMAKE_INSTALL_PREFIX="$dir/install" \
  "${launcher[@]}" >&2
cmake --build "$dir/build" -j "$(nproc)" >&2
cmake --install "$dir/build" >&2
echo "$version" > "$stamp"
echo "$dir/install/lib/cmake/TBB"
