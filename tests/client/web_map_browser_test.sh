#!/usr/bin/env bash
# Runs web_map_browser_test.cjs with the pinned puppeteer-core (test oracles:
# tests/fixtures/package.json) against Debian's /usr/bin/chromium.
#   web_map_browser_test.sh SERVER SESSION REPLAY STATION SOURCE_DIR OUT_DIR
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [[ ! -x /usr/bin/chromium ]]; then
  echo "FAIL: /usr/bin/chromium is missing (scripts/setup installs Debian's chromium)"
  exit 1
fi
. "$here/../fixtures/npm_env.sh"
exec node --test-reporter=spec "$here/web_map_browser_test.cjs" "$@"
