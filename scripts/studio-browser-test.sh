#!/usr/bin/env bash
# The studio's browser test: Debian's Chromium driven by playwright-core against the
# ship-cosim binary (tests/studio/). Installs Chromium with apt when it is missing (as
# root) and the page's node packages when needed; never downloads a browser of its own.
#
# Environment: SHIP_COSIM (default target/release/ship-cosim), STUDIO_EXPERIMENTS
# (default experiments/), SHIP_COSIM_STUDIO_ASSETS (serve the page from a folder instead of
# the binary's embedded copy). Screenshots and downloads go to out/studio/.
set -euo pipefail

cd "$(dirname "$0")/.."

if [ ! -x /usr/bin/chromium ]; then
  echo "studio-browser-test: installing Debian's chromium"
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends chromium
fi

bash scripts/studio-web.sh --deps

node --test tests/studio/
