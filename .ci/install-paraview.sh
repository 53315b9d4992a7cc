#!/usr/bin/env bash
# Installs Debian 12's ParaView 5.11 (pvpython) into a private prefix beside the system VTK, for
# the ParaView test (tests/paraview/): Debian's paraview package cannot be installed together
# with libvtk9-dev, so its two .deb files are unpacked with `dpkg -x` into PREFIX (default
# build/paraview in the checkout, where CMake looks for it) and only the libraries they depend
# on are installed with apt, without upgrading anything. Also installs Xvfb, which ParaView's
# rendering needs (it is built for X only). Idempotent: nothing is downloaded when PREFIX holds
# a pvpython that starts. Run as root.
#   bash .ci/install-paraview.sh [PREFIX]
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
cd "$(dirname "$0")/.."
prefix=$(realpath -m "${1:-build/paraview}")
pvpython=$prefix/usr/bin/pvpython
run_pvpython() {
  LD_LIBRARY_PATH="$prefix/usr/lib/x86_64-linux-gnu:$prefix/usr/lib/x86_64-linux-gnu/paraview-5.11" \
    PYTHONPATH="$prefix/usr/lib/python3/dist-packages" "$pvpython" "$@"
}
# Another apt client (a second checkout's install) is waited for, not failed on: dpkg's lock
# by apt's own timeout, the package lists' lock (apt-get update) by retrying.
apt_get() { apt-get -o DPkg::Lock::Timeout=600 -o Acquire::Retries=3 "$@"; }
update_lists() {
  for _ in $(seq 60); do apt_get update -qq && return 0; sleep 10; done
  return 1
}
installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }

missing=()
for p in xvfb xauth; do installed "$p" || missing+=("$p"); done
if [[ -x $pvpython ]] && ((${#missing[@]} == 0)) &&
  run_pvpython -c 'import paraview.simple' >/dev/null 2>&1; then
  echo "ParaView: $pvpython is installed"
  exit 0
fi

debs=$prefix/debs
mkdir -p "$debs"
if ! compgen -G "$debs/paraview_*.deb" >/dev/null || ! compgen -G "$debs/python3-paraview_*.deb" >/dev/null; then
  apt-cache show paraview >/dev/null 2>&1 || update_lists
  # As root into a root-owned directory apt warns that the download is "unsandboxed": harmless.
  (cd "$debs" && apt_get download -qq paraview python3-paraview)
fi
for f in "$debs"/paraview_*.deb "$debs"/python3-paraview_*.deb; do
  [[ -f $f ]] || { echo "install-paraview.sh: no $f after apt-get download" >&2; exit 1; }
done

# The libraries both packages depend on: first choice of each alternative, version
# constraints dropped, without the two packages themselves and python3:any.
depends=()
for f in "$debs"/paraview_*.deb "$debs"/python3-paraview_*.deb; do
  while IFS= read -r dep; do
    dep=${dep%%|*}
    dep=${dep%%(*}
    dep=${dep//[[:space:]]/}
    case $dep in "" | paraview | python3-paraview | python3:any) continue ;; esac
    installed "$dep" || depends+=("$dep")
  done < <(dpkg-deb -f "$f" Depends | tr ',' '\n')
done
depends+=("${missing[@]}")
if ((${#depends[@]})); then
  # With the lists as they are first; when they name versions the mirror no longer has, again
  # after refreshing them.
  apt_get install -y -qq --no-upgrade --no-install-recommends "${depends[@]}" ||
    { update_lists && apt_get install -y -qq --no-upgrade --no-install-recommends "${depends[@]}"; }
fi

for f in "$debs"/paraview_*.deb "$debs"/python3-paraview_*.deb; do dpkg -x "$f" "$prefix"; done
run_pvpython -c 'import paraview.simple' >/dev/null
echo "ParaView: installed $pvpython"
