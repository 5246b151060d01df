#!/bin/sh
# Installs what gilab needs on Debian 12, and nothing when it is all there already.
set -eu
PACKAGES="g++ make cmake binutils pkg-config
  libembree-dev libopenimageio-dev libopencolorio-dev libtinyxml2-dev libglm-dev libtbb-dev
  libcli11-dev libtinyobjloader-dev libgtest-dev"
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
