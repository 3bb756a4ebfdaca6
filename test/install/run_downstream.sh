#!/usr/bin/env bash
# install.downstream: install the build tree into a temporary prefix, check the
# tree, then build and run test/install/downstream against it with
# find_package(libcov CONFIG) and with pkg-config. No network, no root.
# usage: run_downstream.sh BUILD_DIR DOWNSTREAM_SRC WORK_DIR [CMAKE] [MAKE_PROGRAM]
set -euo pipefail
build=$1 src=$2 work=$3 cmake=${4:-cmake} makeprog=${5:-}
fail() { echo "install.downstream: FAIL: $*" >&2; exit 1; }
step() { echo "== $*"; }

rm -rf "$work"
mkdir -p "$work"
prefix=$work/prefix

step "cmake --install $build --prefix $prefix"
"$cmake" --install "$build" --prefix "$prefix" > "$work/install.log" || { cat "$work/install.log"; fail "cmake --install"; }

# ---- the tree ----------------------------------------------------------------
cfg=$(find "$prefix" -path '*/cmake/libcov/libcovConfig.cmake' | head -n1)
[ -n "$cfg" ] || fail "no libcovConfig.cmake under $prefix"
libdir=$(dirname "$(dirname "$(dirname "$cfg")")")
echo "libdir: ${libdir#"$prefix"/}"
for f in include/libcov/cov.h include/libcov/mapfile.h etc/libcov/libcov.toml etc/default/libcov \
         "${libdir#"$prefix"/}/pkgconfig/libcov.pc" "${libdir#"$prefix"/}/pkgconfig/libcov-io.pc" \
         "${libdir#"$prefix"/}/cmake/libcov/libcovConfigVersion.cmake" \
         "${libdir#"$prefix"/}/cmake/libcov/libcovTargets.cmake" bin/covtool; do
  [ -e "$prefix/$f" ] || fail "missing $f"
done
compgen -G "$libdir/libcov.so*" > /dev/null || [ -e "$libdir/libcov.a" ] || fail "no libcov.so or libcov.a in $libdir"
cmp -s "$prefix/etc/libcov/libcov.toml" "$(dirname "$src")/../../daemons/etc/libcov.toml" \
  || fail "etc/libcov/libcov.toml differs from daemons/etc/libcov.toml"
have_daemons=0
if [ -e "$prefix/bin/covmap" ]; then
  have_daemons=1
  for f in include/lcmtypes/cov_nav_t.h include/lcmtypes/cov/nav_t.hpp share/libcov/lcmtypes/nav_t.lcm \
           "${libdir#"$prefix"/}/libcov_lcmtypes_c.a" lib/systemd/system/covmap.service \
           lib/systemd/system/covnav.service; do
    [ -e "$prefix/$f" ] || fail "missing $f"
  done
  # Each unit starts an installed binary, with flags that binary accepts.
  for unit in "$prefix"/lib/systemd/system/cov*.service; do
    exec_line=$(sed -n 's/^ExecStart=//p' "$unit")
    bin=${exec_line%% *}
    [ -x "$bin" ] || fail "$(basename "$unit"): ExecStart binary $bin not installed"
    grep -qx "EnvironmentFile=-$prefix/etc/default/libcov" "$unit" || fail "$(basename "$unit"): EnvironmentFile"
    grep -qx 'Restart=on-failure' "$unit" || fail "$(basename "$unit"): Restart"
    help=$("$bin" --help 2>&1) || fail "$bin --help exited non-zero"
    for flag in $(grep -o -- '--[a-z-]*' <<< "$exec_line"); do
      grep -q -- "$flag" <<< "$help" || fail "$(basename "$unit"): $bin does not know $flag"
    done
    grep -q -- "--config $prefix/etc/libcov/libcov.toml" <<< "$exec_line" || fail "$(basename "$unit"): --config path"
  done
  grep -qx 'StateDirectory=libcov' "$prefix/lib/systemd/system/covmap.service" || fail "covmap.service: StateDirectory"
  grep -q -- '--checkpoint /var/lib/libcov/covmap.checkpoint' "$prefix/lib/systemd/system/covmap.service" \
    || fail "covmap.service: --checkpoint"
  "$prefix/bin/covmap" --version > /dev/null || fail "installed covmap --version"
  # Unit syntax, where systemd-analyze can run (its complaints about this host's
  # own setup are ignored; those naming our unit files are not).
  if command -v systemd-analyze > /dev/null; then
    v=$(cd "$prefix/lib/systemd/system" && timeout 20 systemd-analyze verify --man=no ./cov*.service 2>&1 || true)
    if grep -E 'cov[a-z]*\.service' <<< "$v"; then fail "systemd-analyze verify"; fi
  fi
fi
"$prefix/bin/covtool" --version > /dev/null || fail "installed covtool --version"

# ---- find_package(libcov CONFIG) ----------------------------------------------
gen=()
if [ -n "$makeprog" ] && [[ "$(basename "$makeprog")" == ninja* ]]; then
  gen=(-G Ninja "-DCMAKE_MAKE_PROGRAM=$makeprog")
fi
sflags=${COV_DOWNSTREAM_FLAGS:-}  # sanitizer flags when the installed build is instrumented
if [ -n "$sflags" ]; then
  gen+=("-DCMAKE_C_FLAGS=$sflags" "-DCMAKE_CXX_FLAGS=$sflags" "-DCMAKE_EXE_LINKER_FLAGS=$sflags")
fi
step "configure + build the downstream project"
"$cmake" -S "$src" -B "$work/build" "${gen[@]}" -DCMAKE_BUILD_TYPE=Release \
  "-DCMAKE_PREFIX_PATH=$prefix" -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON > "$work/configure.log" 2>&1 \
  || { cat "$work/configure.log"; fail "downstream configure"; }
grep -q "libcov 0\.[0-9.]* from $libdir/cmake/libcov" "$work/configure.log" \
  || { cat "$work/configure.log"; fail "libcov not found in the prefix"; }
"$cmake" --build "$work/build" > "$work/build.log" 2>&1 || { cat "$work/build.log"; fail "downstream build"; }

step "run downstream_core"
out_cmake=$("$work/build/downstream_core") || fail "downstream_core exited non-zero: $out_cmake"
echo "$out_cmake"
grep -q '^downstream core OK$' <<< "$out_cmake" || fail "downstream_core output"
if [ "$have_daemons" = 1 ]; then
  [ -x "$work/build/downstream_lcm" ] || fail "downstream_lcm not built (cov::lcmtypes_* missing?)"
  step "run downstream_lcm"
  out=$("$work/build/downstream_lcm") || fail "downstream_lcm exited non-zero: $out"
  echo "$out"
  grep -q '^downstream lcmtypes OK$' <<< "$out" || fail "downstream_lcm output"
fi

# ---- pkg-config ------------------------------------------------------------------
if command -v pkg-config > /dev/null; then
  export PKG_CONFIG_PATH="$libdir/pkgconfig${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
  cc=${CC:-cc} cxx=${CXX:-c++}
  flags=$(pkg-config --cflags --libs libcov) || fail "pkg-config libcov"
  echo "pkg-config --cflags --libs libcov: $flags"
  grep -q -- "-I$prefix/include" <<< "$flags" || fail "libcov.pc: no -I$prefix/include"
  grep -q -- '-lcov' <<< "$flags" && grep -q -- '-lm' <<< "$flags" || fail "libcov.pc: -lcov -lm"
  step "cc main.c \$(pkg-config --cflags --libs libcov)"
  # shellcheck disable=SC2086
  "$cc" $sflags -std=c11 -DDOWNSTREAM_NO_IO "$src/main.c" -o "$work/core_pc" $flags "-Wl,-rpath,$libdir" \
    || fail "compile main.c with libcov.pc"
  out=$("$work/core_pc") || fail "core_pc exited non-zero"
  grep -q '^downstream core OK$' <<< "$out" || fail "core_pc output"
  # Same code, same map: the libcov-io build prints the same CRC as the CMake one.
  step "cc main.c \$(pkg-config --cflags --libs libcov-io)"
  flags=$(pkg-config --cflags --libs libcov-io) || fail "pkg-config libcov-io"
  # shellcheck disable=SC2086
  "$cc" $sflags -std=c11 "$src/main.c" -o "$work/io_pc" $flags "-Wl,-rpath,$libdir" || fail "compile main.c with libcov-io.pc"
  out=$("$work/io_pc") || fail "io_pc exited non-zero"
  [ "$out" = "$out_cmake" ] || fail "pkg-config build prints '$out', CMake build '$out_cmake'"
  if [ "$have_daemons" = 1 ]; then
    step "c++ main.cpp \$(pkg-config --cflags --libs libcov-lcmtypes)"
    flags=$(pkg-config --cflags --libs libcov-lcmtypes) || fail "pkg-config libcov-lcmtypes"
    # shellcheck disable=SC2086
    "$cxx" $sflags -std=c++17 "$src/main.cpp" -o "$work/lcm_pc" $flags || fail "compile main.cpp with libcov-lcmtypes.pc"
    "$work/lcm_pc" | grep -q '^downstream lcmtypes OK$' || fail "lcm_pc output"
  fi
else
  echo "pkg-config not installed: pkg-config checks skipped"
fi
echo "install.downstream: OK"
