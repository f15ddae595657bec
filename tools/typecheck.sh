#!/usr/bin/env bash
# mypy over the whole project. The editable install maps the top-level folders onto the
# package `rdsl` through an import hook that mypy cannot follow, so this script lays out a
# tree of symlinks (`rdsl/ast_spec -> ../ast_spec`, ...) in a temporary folder and checks
# the packages there. Usage: tools/typecheck.sh [extra mypy arguments]
set -euo pipefail
top="$(cd "$(dirname "$0")/.." && pwd)"
tree="$(mktemp -d)"
trap 'rm -rf "$tree"' EXIT
mkdir -p "$tree/rdsl"
for f in "$top"/rdsl/*.py; do ln -s "$f" "$tree/rdsl/"; done
for pkg in ast_spec aspects analysis backends robots; do ln -s "$top/$pkg" "$tree/rdsl/$pkg"; done
cd "$tree"
python3 -m mypy --config-file "$top/pyproject.toml" -p rdsl "$@"
