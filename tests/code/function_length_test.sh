#!/usr/bin/env bash
# Fails when a function in lib/, server/ or client/ is longer than the style
# guide's 80 lines, naming each such function with its file, first line and
# length. A function's length is its lines from the signature's first line to
# the closing brace, both included, as Universal Ctags reports them.
#   function_length_test.sh [SOURCE_DIR]   (default: the tree holding this script)
set -euo pipefail

# Universal Ctags alone reports where a function ends (--_xformat's %e);
# Exuberant Ctags, the other "ctags", knows neither the option nor the field.
if ! command -v ctags >/dev/null 2>&1 || ! ctags --version 2>/dev/null | grep -q "Universal Ctags"; then
  echo "function_length_test: Universal Ctags is missing (Debian package universal-ctags; scripts/setup installs it)" >&2
  exit 1
fi

limit=80
root=${1:-$(cd "$(dirname "$0")/../.." && pwd)}

cd "$root"
tags=$(ctags -x --_xformat="%n	%e	%F	%N" --kinds-c++=f --languages=c++ -R lib server client)
if [ -z "$tags" ]; then
  echo "function_length_test: ctags found no functions in $root/{lib,server,client}" >&2
  exit 1
fi
# A function without an end line cannot be measured: that fails too.
long=$(awk -F'\t' -v limit="$limit" '
  $2 !~ /^[0-9]+$/ { printf "%s:%d: %s has no end line\n", $3, $1, $4; next }
  { len = $2 - $1 + 1; if (len > limit) printf "%s:%d: %s is %d lines\n", $3, $1, $4, len }' <<<"$tags" | sort)
if [ -n "$long" ]; then
  echo "function_length_test: functions longer than $limit lines (split them into their phases):" >&2
  echo "$long" >&2
  exit 1
fi
echo "function_length_test: $(wc -l <<<"$tags") functions in lib/, server/, client/, none longer than $limit lines"
