#!/usr/bin/env bash
# Writes outputs.sha256 from the runs in cases.txt, made with the given perigran executable:
#   tests/sim/golden_outputs/make_hashes.sh BUILD/perigran
# Run it only when an output is meant to change, and say why in the commit.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
exe=$(realpath "$1")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$here/../../../examples/scenes/paper.toml" "$work/paper.toml"
cd "$work"
: >hashes
while IFS='|' read -r name files args; do
  name=$(echo $name); files=$(echo $files)
  [[ -z $name || $name == \#* ]] && continue
  # shellcheck disable=SC2086
  "$exe" run paper.toml --out "$name" $args >/dev/null
  (cd "$name" && for f in $files; do find $f -type f | sort; done) | while read -r f; do
    (cd "$name" && sha256sum "$f") | sed "s#  #  $name/#"
  done >>hashes
done <"$here/cases.txt"
cp hashes "$here/outputs.sha256"
cat "$here/outputs.sha256"
