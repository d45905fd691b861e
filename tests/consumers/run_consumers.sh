#!/usr/bin/env bash
# Installs the build tree into a fresh prefix, builds examples/c-pkgconfig (only
# `pkg-config --cflags --libs mvfit`) and examples/c-cmake (find_package(mvfit))
# against it, runs both and checks they print the default model's counts.
# Usage: run_consumers.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build="$1" src="$2" work="$3"
rm -rf "$work"
mkdir -p "$work"
prefix="$work/prefix"

echo "== cmake --install $build --prefix $prefix"
cmake --install "$build" --prefix "$prefix" >"$work/install.log"

pc="$(find "$prefix" -name mvfit.pc -print -quit)"
cfg="$(find "$prefix" -name mvfitConfig.cmake -print -quit)"
[ -n "$pc" ] || { echo "FAIL: mvfit.pc not installed"; exit 1; }
[ -n "$cfg" ] || { echo "FAIL: mvfitConfig.cmake not installed"; exit 1; }
libdir="$(dirname "$(dirname "$pc")")"
ls "$libdir"/libmvfit.so* >/dev/null || { echo "FAIL: libmvfit.so not in $libdir"; exit 1; }
[ -f "$prefix/include/mvfit/mvfit.h" ] || { echo "FAIL: headers not installed"; exit 1; }

export PKG_CONFIG_PATH="$(dirname "$pc")"
echo "== pkg-config: $(pkg-config --cflags --libs mvfit) (version $(pkg-config --modversion mvfit))"
# The flags must point into the fresh prefix, not at the source or build tree.
[ "$(realpath "$(pkg-config --variable=includedir mvfit)")" = "$(realpath "$prefix/include")" ] &&
  [ "$(realpath "$(pkg-config --variable=libdir mvfit)")" = "$(realpath "$libdir")" ] ||
  { echo "FAIL: pkg-config includedir/libdir do not point into $prefix"; exit 1; }

echo "== build examples/c-pkgconfig"
mkdir -p "$work/pc"
make -s -C "$src/examples/c-pkgconfig" OUT="$work/pc"

echo "== build examples/c-cmake"
cmake -S "$src/examples/c-cmake" -B "$work/cm" -DCMAKE_PREFIX_PATH="$prefix" >"$work/cm.log"
cmake --build "$work/cm" >>"$work/cm.log"

export LD_LIBRARY_PATH="$libdir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
status=0
for exe in "$work/pc/mvfit-counts" "$work/cm/mvfit-counts"; do
  echo "== run $exe"
  out="$("$exe")" || { echo "FAIL: $exe exited non-zero"; status=1; continue; }
  echo "$out"
  # The library that ran must be the installed one.
  # Capture first: `ldd | grep -q` under pipefail fails at random when grep exits
  # early and ldd dies of SIGPIPE.
  deps="$(ldd "$exe")"
  grep -q "libmvfit.so.* => $libdir/libmvfit.so" <<<"$deps" ||
    { echo "FAIL: $exe did not load $libdir/libmvfit.so:"; echo "$deps" | grep mvfit; status=1; }
  for pat in '^vertices [1-9][0-9]*$' '^faces [1-9][0-9]*$' '^joints 24$' '^betas [1-9][0-9]*$' \
             '^landmarks [1-9][0-9]*$'; do
    grep -Eq "$pat" <<<"$out" || { echo "FAIL: $exe output lacks /$pat/"; status=1; }
  done
  echo "$out" | grep -v '^mvfit ' >"$exe.counts"
done
cmp -s "$work/pc/mvfit-counts.counts" "$work/cm/mvfit-counts.counts" ||
  { echo "FAIL: the two consumers disagree"; status=1; }

# SameMajorVersion: a consumer asking for another major version is refused.
mkdir -p "$work/v9"
printf 'cmake_minimum_required(VERSION 3.16)\nproject(v9 LANGUAGES C)\nfind_package(mvfit 9.0 REQUIRED)\n' \
  >"$work/v9/CMakeLists.txt"
if cmake -S "$work/v9" -B "$work/v9/b" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null 2>&1; then
  echo "FAIL: find_package(mvfit 9.0) accepted version $(pkg-config --modversion mvfit)"; status=1
fi
[ $status -eq 0 ] && echo "consumers OK"
exit $status
