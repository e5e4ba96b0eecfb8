#!/usr/bin/env bash
# Installs everything vrz and its tests need on a Debian 12 machine:
# Debian packages, the Python package (editable, with test extras) and the
# npm tools. Safe to run again; it only installs what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

apt_packages=(g++ nodejs npm libtinygltf-dev nlohmann-json3-dev libstb-dev
              espeak-ng libespeak-ng1 festival festvox-kallpc16k chromium)
missing=()
for package in "${apt_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
# Node may come from elsewhere (nvm, a tarball); then Debian's nodejs/npm are not needed.
if command -v node >/dev/null && command -v npm >/dev/null; then
  filtered=()
  for package in "${missing[@]}"; do [[ "$package" == nodejs || "$package" == npm ]] || filtered+=("$package"); done
  missing=("${filtered[@]}")
fi
if ((${#missing[@]})); then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "setup: apt-get install ${missing[*]}" >&2
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

python3 -m pip install --quiet --disable-pip-version-check -e '.[test,bench]'
command -v pyenv >/dev/null && pyenv rehash || true

if [ ! -d node_modules/gltf-validator ] || [ ! -d node_modules/mikktspace ] || [ ! -d node_modules/three ] || [ ! -d node_modules/esbuild ] || [ ! -d node_modules/@pixiv/three-vrm ] || [ ! -d node_modules/iwer ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  npm ci --no-audit --no-fund --loglevel=error
fi
# The runtime page of `vrz serve` (three.js, three-vrm bundled by esbuild into vrz_cli/runtime/dist; wheels ship it).
node vrz_cli/runtime/build.mjs >/dev/null
echo "setup: done ($(python3 -c 'import vrz_cli; print("vrz", vrz_cli.__version__)'))" >&2
