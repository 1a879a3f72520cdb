#!/usr/bin/env bash
# Every tool follows the one command-line convention (util/command_line.h): `--help` prints a usage
# line and exits 0, an unknown option exits 2 with a message naming it. Runs every executable in
# DIR (test executables aside), so a new tool without --help fails it. Run by ctest (tools_help)
# on the devel space, and by scripts/check_install.sh on the install space.
#   scripts/check_tools_help.sh [DIR]     (default: .ws/devel/lib/listereo)
# 60 s per call: only against a hang (a loaded machine took 13 s to load LibTorch and PCL for --help).
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dir="${1:-$root/.ws/devel/lib/listereo}"
failed=0 checked=0
for exe in "$dir"/*; do
  name=$(basename "$exe")
  [ -f "$exe" ] && [ -x "$exe" ] || continue
  case "$name" in test_*) continue ;; esac
  checked=$((checked + 1))
  out=$(timeout 60 "$exe" --help 2>&1); rc=$?
  if [ $rc -ne 0 ]; then
    echo "check_tools_help: $name --help exited $rc:"; echo "$out" | head -n 5; failed=1
  elif ! grep -q "^usage: " <<<"$out"; then
    echo "check_tools_help: $name --help printed no 'usage: ' line:"; echo "$out" | head -n 5; failed=1
  fi
  out=$(timeout 60 "$exe" --no-such-option 2>&1); rc=$?
  if [ $rc -ne 2 ] || ! grep -q -- "--no-such-option" <<<"$out"; then
    echo "check_tools_help: $name --no-such-option exited $rc (expected 2, naming the option):"; echo "$out" | head -n 5
    failed=1
  fi
done
[ $checked -gt 0 ] || { echo "check_tools_help: no executable in $dir"; exit 1; }
[ $failed -eq 0 ] && echo "check_tools_help: $checked tools: --help exits 0 with a usage line, an unknown option exits 2"
exit $failed
