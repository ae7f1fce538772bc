#!/usr/bin/env bash
# Check (and, as root, install) the system libraries Qt, VTK and the virtual display need.
# Debian/Ubuntu package names; QtInteractor needs a real X server (Xvfb) with Mesa OpenGL.
set -euo pipefail

PACKAGES=(
    xvfb xauth
    libxcb-icccm4 libxcb-image0 libxcb-keysyms1 libxcb-randr0 libxcb-render-util0
    libxcb-shape0 libxcb-xinerama0 libxcb-xkb1 libxkbcommon-x11-0 libxcb-cursor0
    libdbus-1-3 libfontconfig1 libgl1 libegl1 libgl1-mesa-dri libglu1-mesa
    libxrender1 libxext6
)

if ! command -v dpkg-query >/dev/null 2>&1; then
    echo "system-deps: no dpkg here; install the equivalents of: ${PACKAGES[*]}" >&2
    exit 0
fi

missing=()
for pkg in "${PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$pkg")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
    echo "system-deps: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
    echo "system-deps: missing system packages; run:" >&2
    echo "  sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
    exit 1
fi
