#!/usr/bin/env bash
# Installs what mailbot needs: the system ROS 1 packages (apt) and the pinned PyPI packages (.venv).
# Idempotent: when nothing is missing it only checks, in about a second.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH   # P1: Debian's python3, not a pyenv shim
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
die() { echo "setup: $*" >&2; exit 1; }

# --- which OS, which column of ros-packages.tsv --------------------------------------------------
os_release=${MAILBOT_OS_RELEASE:-/etc/os-release}   # overridable so the refusal can be tested
[ -r "$os_release" ] || die "cannot tell the OS (no $os_release); mailbot needs Debian 12 or Ubuntu 20.04 with ROS 1"
. "$os_release"
case "${ID:-}:${VERSION_ID:-}" in
  debian:12)    column=1 ;;
  ubuntu:20.04) column=2 ;;
  *) die "unsupported OS '${PRETTY_NAME:-unknown}': mailbot needs Debian 12 (ROS 1 from the Debian archive) or Ubuntu 20.04 (ROS Noetic from packages.ros.org); the packages are listed in scripts/ros-packages.tsv" ;;
esac
mapfile -t pkgs < <(grep -v '^#' scripts/ros-packages.tsv | awk -v c="$column" 'NF { p = $c; if (p != "-") print p }')

# --- system packages --------------------------------------------------------------------------
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${#missing[@]} system packages: ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || die "need root (or sudo) to apt-get install: ${missing[*]}"
    sudo="sudo"
  fi
  if [ "$column" = 2 ] && ! grep -rqs packages.ros.org /etc/apt/sources.list /etc/apt/sources.list.d; then
    die "Ubuntu 20.04: add the ROS apt repository (http://packages.ros.org/ros/ubuntu focal main) first; see http://wiki.ros.org/noetic/Installation/Ubuntu"
  fi
  $sudo apt-get update -qq >/dev/null 2>&1 || die "apt-get update failed: no access to the package archive (needed: ${missing[*]})"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null \
    || die "apt-get install failed for: ${missing[*]}"
fi

# --- the venv ---------------------------------------------------------------------------------
# A venv is trusted only when its stamp matches requirements.txt and its imports work; anything
# else (half-made, interrupted, stale) is removed and rebuilt.
want=$(sha256sum requirements.txt | cut -d' ' -f1)
stamp=.venv/.mailbot-requirements
check='import rospy, cv2, cv_bridge, numpy, rosbags, serial, astar, yaml, pydantic, segno, hypothesis, matplotlib, pytest, pytest_timeout, zxingcpp, fastapi, uvicorn, python_multipart, httpx, argon2, playwright'
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ] && .venv/bin/python3 -c "$check" 2>/dev/null; then
  exit 0
fi
echo "setup: building .venv from requirements.txt"
rm -rf .venv
/usr/bin/python3 -m venv --system-site-packages .venv || die "could not create .venv with /usr/bin/python3 (is python3-venv installed?)"
.venv/bin/python3 -m pip install -q --disable-pip-version-check -r requirements.txt 2>&1 | grep -v "is ignored: it is neither" >&2 || true
.venv/bin/python3 -c "$check" || { rm -rf .venv; die "the venv does not import what it must ($check); removed it"; }
echo "$want" > "$stamp"
echo "setup: done"
