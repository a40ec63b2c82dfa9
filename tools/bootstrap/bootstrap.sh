#!/bin/sh
# One place that installs what the build needs on Debian 12, only when something is missing.
# Called by the Makefile before any build; a second run with everything present costs one dpkg query.
#   tools/bootstrap/bootstrap.sh host|cross|sim|fuzz|analysis|all
set -eu
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)

pkgs_host="gcc g++ make pkg-config valgrind libcmocka-dev"
pkgs_cross="gcc-mipsel-linux-gnu binutils-mipsel-linux-gnu libc6-dev-mipsel-cross qemu-user"
pkgs_sim="libbox2d-dev liblcm-dev liblcm-bin libglib2.0-dev libcairo2-dev libyaml-dev libsdl2-dev iproute2 util-linux python3"
pkgs_fuzz="clang libclang-rt-14-dev"
# Experiments over many runs (GNU parallel) and their statistics and plots (scipy, matplotlib).
pkgs_analysis="parallel python3-numpy python3-scipy python3-matplotlib"

want=""
for what in "$@"; do
  case "$what" in
    host)  want="$want $pkgs_host" ;;
    cross) want="$want $pkgs_cross" ;;
    sim)   want="$want $pkgs_sim" ;;
    fuzz)  want="$want $pkgs_fuzz" ;;
    analysis) want="$want $pkgs_analysis" ;;
    all)   want="$want $pkgs_host $pkgs_cross $pkgs_sim" ;;
    *) echo "bootstrap: unknown part '$what'" >&2; exit 2 ;;
  esac
done

missing=""
for p in $want; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed"; then
    missing="$missing $p"
  fi
done

if [ -n "$missing" ]; then
  echo "bootstrap: installing Debian packages:$missing"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  # shellcheck disable=SC2086
  $sudo apt-get install -y -qq --no-install-recommends $missing >/dev/null
fi

# The mipsel cmocka for the unit tests under qemu: unpacked from Debian's packages into build/,
# never installed multiarch (it would pull a mipsel libc that may clash with the host's).
case " $* " in
  *" cross "*|*" all "*)
    sysroot="$top/build/sysroot-mipsel"
    if [ ! -f "$sysroot/usr/include/cmocka.h" ]; then
      echo "bootstrap: unpacking libcmocka for mipsel into $sysroot"
      sudo=""
      if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
      if ! dpkg --print-foreign-architectures | grep -qx mipsel; then
        $sudo dpkg --add-architecture mipsel
        $sudo apt-get update -qq
      fi
      dl=$(mktemp -d)
      (cd "$dl" && apt-get download -qq libcmocka0:mipsel libcmocka-dev:mipsel >/dev/null 2>&1) || {
        $sudo apt-get update -qq
        (cd "$dl" && apt-get download -qq libcmocka0:mipsel libcmocka-dev:mipsel)
      }
      mkdir -p "$sysroot"
      for deb in "$dl"/*.deb; do dpkg -x "$deb" "$sysroot"; done
      rm -rf "$dl"
    fi
    ;;
esac
exit 0
