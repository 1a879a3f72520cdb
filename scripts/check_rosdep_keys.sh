#!/usr/bin/env bash
# Resolves every dependency key of package.xml with rosdep, offline, against Debian's ROS keys
# (/usr/share/python3-rosdep2/debian.yaml, from python3-rosdep2) and scripts/rosdep/base.yaml (the
# system keys, as rosdistro's base.yaml names them), then checks each Debian package it resolves to
# is known to apt. Exits non-zero naming each key that does not resolve. Run by ctest (rosdep_keys).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
debian_keys=/usr/share/python3-rosdep2/debian.yaml
[ -f "$debian_keys" ] || { echo "check_rosdep_keys: $debian_keys missing (apt-get install python3-rosdep2)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/sources.list.d" "$tmp/home"
printf 'yaml file://%s debian\nyaml file://%s\n' "$debian_keys" "$root/scripts/rosdep/base.yaml" \
  > "$tmp/sources.list.d/10-local.list"
# No rosdistro index on the network: an empty local one.
printf '%%YAML 1.1\n---\ndistributions: {}\ntype: index\nversion: 4\n' > "$tmp/index.yaml"
export ROSDEP_SOURCE_PATH="$tmp/sources.list.d" ROS_HOME="$tmp/home" ROSDISTRO_INDEX_URL="file://$tmp/index.yaml"
export PATH="/usr/bin:/bin:$PATH"
rosdep update >/dev/null 2>&1 || { echo "check_rosdep_keys: rosdep update on the local sources failed" >&2; exit 1; }
keys=$(python3 - "$root/package.xml" <<'PY'
import sys, xml.etree.ElementTree as ET
tags = ("depend", "build_depend", "build_export_depend", "exec_depend", "test_depend", "buildtool_depend")
print("\n".join(sorted({e.text.strip() for t in tags for e in ET.parse(sys.argv[1]).getroot().iter(t)})))
PY
)
# One rosdep call for all keys (each call costs seconds): it prints "#ROSDEP[key]" and the Debian
# packages per resolved key, and an error per key it cannot resolve.
resolved=$(rosdep resolve $keys --os=debian:bookworm 2>"$tmp/errors" || true)
# Keys followed by packages (an unresolved key in a batch still gets its "#ROSDEP[key]" line).
ok_keys=$(awk '/^#ROSDEP\[/ {key = substr($0, 9, length($0) - 9); next} /^#/ {next} NF && key != "" {print key; key = ""}' <<<"$resolved")
failed=0
for key in $keys; do
  if ! grep -qxF "$key" <<<"$ok_keys"; then
    echo "package.xml: rosdep key '$key' does not resolve on Debian: $(grep -F "$key" "$tmp/errors" | head -1)" >&2
    failed=1
  fi
done
debs=$(grep -v '^#' <<<"$resolved" | tr ' ' '\n' | grep -v '^$' | sort -u)
if ! apt-cache show $debs >/dev/null 2>&1; then  # one call; per package only to name the unknown one
  for deb in $debs; do
    apt-cache show "$deb" >/dev/null 2>&1 || { echo "package.xml: a key resolves to '$deb', unknown to apt" >&2; failed=1; }
  done
fi
[ $failed -eq 0 ] && echo "check_rosdep_keys: $(wc -w <<<"$keys") keys resolve to $(wc -w <<<"$debs") Debian packages"
exit $failed
