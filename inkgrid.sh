#!/usr/bin/env bash
# inkgrid.sh: the quick start. On Debian 12 it installs the packages inkgrid needs (apt-get, with
# sudo when not root), configures CMake in Release, builds incrementally, then runs.
#
#   ./inkgrid.sh render [ARGS...]   render (no ARGS: the built-in kitchen scene to inkgrid.png in
#                                   the current directory); ARGS are those of 'inkgrid render',
#                                   e.g. a scene and -o FILE, paths taken from the current directory
#   ./inkgrid.sh test [ARGS...]     run every test through CTest (ARGS go to ctest)
#   ./inkgrid.sh build              install and build only
#   ./inkgrid.sh deps               install the packages only
#   ./inkgrid.sh test-asan [ARGS]   build the tests with AddressSanitizer and UndefinedBehavior-
#                                   Sanitizer in build-asan/ and run them (ARGS go to ctest)
#   ./inkgrid.sh bench [ARGS...]    run the benchmark harness (ARGS go to inkgrid-bench)
#
# Environment: BUILD_DIR (default: build), JOBS (default: all cores), INKGRID_WERROR=ON (a
# warning in inkgrid's own code fails the build; .ci/run sets it; read when a build directory is
# first configured).
set -euo pipefail
# The script stays in the caller's directory, so that paths given to it (a scene, -o FILE) mean
# what they mean there; the build directory is found from the script's own place.
root=$(cd "$(dirname "$0")" && pwd)
# BUILD_DIR, when relative, is taken inside the repository, as it always was.
in_root() { case $1 in /*) echo "$1" ;; *) echo "$root/$1" ;; esac; }
build_dir=$(in_root "${BUILD_DIR:-build}")

packages=(
  g++ cmake ninja-build pkg-config
  libembree-dev libglm-dev libopenimageio-dev openimageio-tools libtinyobjloader-dev
  nlohmann-json3-dev catch2 libcli11-dev libtbb-dev
  fonts-dejavu-core
)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=()
  if [ "$(id -u)" != 0 ]; then
    command -v sudo >/dev/null || { echo "inkgrid.sh: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo=(sudo)
  fi
  echo "inkgrid.sh: installing ${missing[*]}" >&2
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q >/dev/null
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null
}

# build [TARGET...]: configure once, then build what changed (everything when no target is named).
build() {
  install_missing
  if [ ! -f "$build_dir/build.ninja" ]; then
    cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DINKGRID_WERROR="${INKGRID_WERROR:-OFF}" >/dev/null
  fi
  local targets=()
  for t in "$@"; do targets+=(--target "$t"); done
  cmake --build "$build_dir" --parallel "${JOBS:-$(nproc)}" "${targets[@]}"
}

# malloc asks the kernel for transparent huge pages (glibc 2.35 and later): the 1.3M-triangle
# OBJ then loads and builds in 1.0 to 1.1 s instead of 1.3 to 1.7 (docs/benchmarks.md).
# glibc reads this only as a program starts, so it is set here for the programs run below.
with_huge_pages() {
  export GLIBC_TUNABLES="glibc.malloc.hugetlb=1${GLIBC_TUNABLES:+:$GLIBC_TUNABLES}"
}

command=${1:-}
[ $# -gt 0 ] && shift
case $command in
  render)
    build inkgrid >&2
    if [ $# -eq 0 ]; then set -- -o inkgrid.png; fi
    with_huge_pages
    exec "$build_dir/apps/inkgrid" render "$@"
    ;;
  test)
    build >&2
    with_huge_pages
    exec ctest --test-dir "$build_dir" --output-on-failure -j "${JOBS:-$(nproc)}" "$@"
    ;;
  build)
    build
    ;;
  deps)
    install_missing
    ;;
  test-asan)
    # -O1: reports still point at the right lines, and renders stay fast enough for the suite.
    # Only what the tests need is built (not inkgrid-bench).
    build_dir=$(in_root "${BUILD_DIR:-build-asan}")
    install_missing
    if [ ! -f "$build_dir/build.ninja" ]; then
      cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DINKGRID_SANITIZE=address,undefined \
        -DINKGRID_WERROR="${INKGRID_WERROR:-OFF}" >/dev/null
    fi
    cmake --build "$build_dir" --parallel "${JOBS:-$(nproc)}" \
      --target inkgrid test_hatch test_render test_cli
    # new_delete_type_mismatch=0: OpenImageIO 2.4's TextureSystem::destroy() deletes its
    # implementation through the base class with a sized delete (its bug, in Debian's build);
    # ASan can only turn this check off as a whole.
    export ASAN_OPTIONS="detect_leaks=1:new_delete_type_mismatch=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
    export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
    # Third-party leaks, each explained in the file.
    export LSAN_OPTIONS="suppressions=$root/tests/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
    exec ctest --test-dir "$build_dir" --output-on-failure -j "${JOBS:-$(nproc)}" "$@"
    ;;
  bench)
    build inkgrid-bench >&2
    with_huge_pages
    exec "$build_dir/apps/inkgrid-bench" "$@"
    ;;
  *)
    [ -n "$command" ] && echo "inkgrid.sh: $command: not a command; the commands are:" >&2
    # The header comment above, up to the first line that is not a comment.
    awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0" >&2
    exit 2
    ;;
esac
