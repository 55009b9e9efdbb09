#!/bin/sh
# Installs the Debian 12 packages the build and the test suite need, and only those missing.
# Idempotent: a machine that has everything runs no apt-get at all.
set -eu

PACKAGES="build-essential cmake pkg-config \
libglm-dev libopenmesh-dev libstb-dev nlohmann-json3-dev libtinygltf-dev libcli11-dev \
libimgui-dev libglfw3-dev libgl-dev libgl1-mesa-dri \
libgtest-dev assimp-testmodels \
clang libclang-rt-14-dev \
xvfb xdotool x11-utils"

missing=""
for p in $PACKAGES; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $p"
    fi
done

if [ -z "$missing" ]; then
    exit 0
fi

echo "installing:$missing"
SUDO=""
if [ "$(id -u)" != "0" ]; then
    SUDO="sudo"
fi
$SUDO apt-get update -qq
# shellcheck disable=SC2086
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing
