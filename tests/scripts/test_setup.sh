#!/usr/bin/env bash
# Requirement: scripts/setup in a copied checkout, whose build/CMakeCache.txt names the source
# folder it was copied from, reconfigures build/ in place instead of failing with "CMakeCache.txt
# directory is different". Cheap: a fake checkout with an empty CMake project, no packages.
# Usage: test_setup.sh [path/to/scripts/setup]
set -euo pipefail
setup="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/scripts/setup}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/original/scripts" "$work/original/build"
cp "$setup" "$work/original/scripts/setup"
printf 'cmake_minimum_required(VERSION 3.13)\nproject(fake NONE)\n' > "$work/original/CMakeLists.txt"
(cd "$work/original/build" && cmake .. > /dev/null)
cp -r "$work/original" "$work/copy"
rm -rf "$work/original" # as after a move; a copy beside its original fails the same way
out="$(THROMBOSIM_SETUP_PACKAGES=0 "$work/copy/scripts/setup" 2>&1)" || {
  echo "FAIL: scripts/setup failed in a copied checkout:"
  echo "$out"
  exit 1
}
cached="$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$work/copy/build/CMakeCache.txt")"
if [ "$cached" != "$work/copy" ]; then
  echo "FAIL: build/ is configured for '$cached', not '$work/copy'"
  exit 1
fi
case "$out" in
  *reconfiguring*) ;;
  *) echo "FAIL: scripts/setup did not say that it reconfigured:"; echo "$out"; exit 1 ;;
esac
# A second run finds the cache current and leaves it alone.
out="$(THROMBOSIM_SETUP_PACKAGES=0 "$work/copy/scripts/setup" 2>&1)"
case "$out" in
  *reconfiguring*) echo "FAIL: reconfigured a current build folder"; exit 1 ;;
esac
echo "OK"
