#!/usr/bin/env bash
# Builds the studio's page (src/studio/web) into src/studio/web/dist/, which is committed:
# the ship-cosim binary embeds it, so cargo never needs Node.
#
#   scripts/studio-web.sh            npm ci if needed, then the build
#   scripts/studio-web.sh --deps     npm ci if needed, nothing else
#   scripts/studio-web.sh --check    npm ci if needed, build into a temporary folder and fail
#                                    if the committed dist/ is not that build
#
# npm ci runs only when node_modules is missing or was installed from another lockfile
# (a hash of package-lock.json is kept in node_modules/).
set -euo pipefail

cd "$(dirname "$0")/../src/studio/web"

mode=build
case "${1:-}" in
  "") ;;
  --deps) mode=deps ;;
  --check) mode=check ;;
  *) echo "usage: $0 [--deps|--check]" >&2; exit 2 ;;
esac

command -v npm >/dev/null || { echo "studio-web: npm is needed (Node.js 18 or later)" >&2; exit 1; }

lock_hash=$(sha256sum package-lock.json | cut -d' ' -f1)
stamp=node_modules/.studio-lock-sha256
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$lock_hash" ]; then
  echo "studio-web: npm ci"
  npm ci --no-audit --no-fund
  echo "$lock_hash" > "$stamp"
fi

case "$mode" in
  deps) ;;
  build)
    npm run --silent build
    echo "studio-web: built src/studio/web/dist/"
    ;;
  check)
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' EXIT
    node build.mjs --outdir "$tmp"
    if ! diff -r "$tmp" dist >/dev/null; then
      echo "studio-web: src/studio/web/dist/ is not the build of the sources; run scripts/studio-web.sh and commit dist/" >&2
      diff -rq "$tmp" dist >&2 || true
      exit 1
    fi
    echo "studio-web: dist/ is up to date"
    ;;
esac
