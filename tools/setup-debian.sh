#!/bin/sh
# Installs what gilab needs on Debian 12, and nothing when it is all there already.
#   sh tools/setup-debian.sh          build and render
#   sh tools/setup-debian.sh --test   also what the test suite uses: headless Chromium for the
#                                     compare report, clang with libFuzzer and the sanitizers,
#                                     libabigail for the plugin ABI check, pybind11, NumPy and
#                                     pytest for the Python module (matplotlib for its example),
#                                     Blender for the add-on's headless tests
set -eu
PACKAGES="g++ make cmake binutils pkg-config
  libembree-dev libopenimageio-dev libopencolorio-dev libtinyxml2-dev libglm-dev libtbb-dev
  libcli11-dev libtinyobjloader-dev libgtest-dev nlohmann-json3-dev fonts-dejavu-core libcgal-dev zlib1g-dev
  libopenmpi-dev openmpi-bin"
if [ "${1:-}" = "--test" ]; then
  PACKAGES="$PACKAGES chromium clang libclang-rt-14-dev abigail-tools
    pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib blender"
fi
missing=""
for p in $PACKAGES; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "gilab setup: installing$missing"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y $missing
fi
