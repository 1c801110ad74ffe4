#!/usr/bin/env bash
# Installs what the build and the tests need on a fresh Debian machine (run as root, with the
# Rust toolchain, Python 3 and a C compiler present): system packages, and a virtual
# environment .venv with the exactly pinned Python packages of tests/python/requirements.txt.
# Safe to run again: it installs only what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

# libclang-dev: bindgen of the `fmi` and `fmi-sys` crates; libfontconfig1-dev and a font: the
# plots; binutils: nm for the exported-symbol check; python3-venv: the virtual environment;
# valgrind: the memory check of the generated FMI call sequences; chromium: the studio's
# browser test (driven by playwright-core, which downloads no browser); nodejs and npm, where
# no Node.js is installed: the studio page's build and its browser test.
packages=(libclang-dev pkg-config libfontconfig1-dev fonts-dejavu-core binutils python3-venv valgrind chromium)
command -v node >/dev/null && command -v npm >/dev/null || packages+=(nodejs npm)
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

requirements=tests/python/requirements.txt
stamp=.venv/.requirements.sha256
wanted=$(sha256sum "$requirements" | cut -d' ' -f1)
if [ ! -x .venv/bin/python ] || [ "$(cat "$stamp" 2>/dev/null)" != "$wanted" ]; then
  echo "setup: creating .venv with the pinned Python packages"
  rm -rf .venv
  python3 -m venv .venv
  .venv/bin/pip install --quiet --disable-pip-version-check -r "$requirements"
  echo "$wanted" > "$stamp"
fi
