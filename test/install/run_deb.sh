#!/usr/bin/env bash
# install.deb: build the .deb with cpack (into WORK_DIR, not the build tree's
# package folder) and check its contents and control fields with dpkg-deb.
# usage: run_deb.sh BUILD_DIR WORK_DIR [CPACK]
set -euo pipefail
build=$1 work=$2 cpack=${3:-cpack}
fail() { echo "install.deb: FAIL: $*" >&2; exit 1; }

rm -rf "$work"
mkdir -p "$work"
echo "== cpack -G DEB"
start=$(date +%s)
(cd "$build" && "$cpack" -G DEB --config "$build/CPackConfig.cmake" -B "$work") > "$work/cpack.log" 2>&1 \
  || { cat "$work/cpack.log"; fail "cpack"; }
echo "cpack took $(( $(date +%s) - start )) s"
debs=("$work"/libcov_*.deb)
[ -f "${debs[0]}" ] || { cat "$work/cpack.log"; fail "no libcov_*.deb in $work"; }
deb=${debs[0]}
echo "package: $(basename "$deb")"

dpkg-deb -I "$deb" > "$work/info.txt" || fail "dpkg-deb -I"
dpkg-deb -c "$deb" > "$work/contents.txt" || fail "dpkg-deb -c"
cat "$work/info.txt"
field() { dpkg-deb -f "$deb" "$1"; }
[ "$(field Package)" = libcov ] || fail "Package: $(field Package)"
[ -n "$(field Maintainer)" ] || fail "no Maintainer"
[ -n "$(field Section)" ] || fail "no Section"
deps=$(field Depends)
[ -n "$deps" ] || fail "no Depends"
for d in libc6 zlib1g; do
  grep -qE "(^|, )$d( |,|$)" <<< "$deps" || fail "Depends lacks $d: $deps"
done

paths=$(awk '{print $6}' "$work/contents.txt" | sed 's|^\./|/|')
has() { grep -qE "^$1\$" <<< "$paths" || fail "package lacks $1"; }
has /usr/include/libcov/cov.h
has '/usr/lib/[a-z0-9_-]+/libcov\.(so.*|a)'
has '/usr/lib/[a-z0-9_-]+/cmake/libcov/libcovConfig\.cmake'
has '/usr/lib/[a-z0-9_-]+/pkgconfig/libcov\.pc'
has /etc/libcov/libcov.toml
has /etc/default/libcov
if grep -q 'usr/bin/covmap$' <<< "$paths"; then
  has /usr/bin/covmap
  has /usr/bin/covnav
  has /lib/systemd/system/covmap.service
  has /lib/systemd/system/covnav.service
  has /usr/include/lcmtypes/cov/nav_t.hpp
  grep -q liblcm1 <<< "$deps" || fail "Depends lacks liblcm1: $deps"
  # The unit inside the package points at the packaged paths.
  dpkg-deb --fsys-tarfile "$deb" | tar -xO ./lib/systemd/system/covmap.service > "$work/covmap.service"
  grep -q '^ExecStart=/usr/bin/covmap --config /etc/libcov/libcov.toml --checkpoint /var/lib/libcov/covmap.checkpoint' \
    "$work/covmap.service" || fail "covmap.service ExecStart: $(grep ExecStart "$work/covmap.service")"
  grep -qx 'EnvironmentFile=-/etc/default/libcov' "$work/covmap.service" || fail "covmap.service EnvironmentFile"
else
  echo "(no daemons in this build: daemon files not checked)"
fi
if grep -qE 'usr/lib/[a-z0-9_-]+/libcov\.so' <<< "$paths"; then
  has '/usr/lib/[a-z0-9_-]+/libcov\.so\.[0-9]+'
fi
# Nothing outside /usr, /etc, /lib/systemd.
bad=$(grep -vE '^/$|^/lib/$|^/(usr|etc|lib/systemd)(/|$)' <<< "$paths" || true)
[ -z "$bad" ] || fail "unexpected paths: $bad"

mkdir -p "$work/control"
dpkg-deb -e "$deb" "$work/control"
grep -qx /etc/libcov/libcov.toml "$work/control/conffiles" || fail "conffiles lacks /etc/libcov/libcov.toml"
grep -qx /etc/default/libcov "$work/control/conffiles" || fail "conffiles lacks /etc/default/libcov"
for s in postinst prerm postrm; do
  [ -x "$work/control/$s" ] || fail "$s not executable"
  sh -n "$work/control/$s" || fail "$s: shell syntax"
done
echo "install.deb: OK"
