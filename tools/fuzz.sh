#!/usr/bin/env bash
# fuzz.sh: build the libFuzzer harnesses (fuzz/) with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer into build-fuzz/, then run each on its seed corpus for a while.
#
#   bash tools/fuzz.sh              # every harness for 60 s each (what .ci/run does)
#   bash tools/fuzz.sh 600 obj      # only fuzz_obj, for 10 minutes
#
# Fails on any crash, sanitizer report, leak, timeout (-timeout per input) or memory blow-up
# (-rss_limit_mb). libFuzzer then writes the input as build-fuzz/artifacts/crash-* (or leak-,
# timeout-, oom-); once the bug is fixed, copy it into fuzz/corpus/NAME/ so that it stays
# tested. New inputs found along the way go to build-fuzz/corpus/NAME/, not into the source tree.
# Needs clang and libclang-rt-dev (libFuzzer's runtime): installed with apt-get when missing.
# Environment: BUILD_DIR (default: build-fuzz), JOBS (default: all cores), INKGRID_WERROR=ON
# (a warning in inkgrid's own code fails the build, as in .ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
seconds=${1:-60}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -eq 0 ] && harnesses=(scene_json obj)
build_dir=${BUILD_DIR:-build-fuzz}

packages=(clang libclang-rt-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=()
  [ "$(id -u)" != 0 ] && sudo=(sudo)
  echo "fuzz.sh: installing ${missing[*]}" >&2
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q >/dev/null
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null
fi
./inkgrid.sh deps

if [ ! -f "$build_dir/build.ninja" ]; then
  cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++ -DINKGRID_FUZZ=ON -DINKGRID_SANITIZE=address,undefined \
    -DINKGRID_BUILD_TESTS=OFF -DINKGRID_WERROR="${INKGRID_WERROR:-OFF}" >/dev/null
fi
targets=()
for h in "${harnesses[@]}"; do targets+=(--target "fuzz_$h"); done
cmake --build "$build_dir" --parallel "${JOBS:-$(nproc)}" "${targets[@]}"

export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
mkdir -p "$build_dir/artifacts"
for h in "${harnesses[@]}"; do
  name=${h%_json}
  corpus="$build_dir/corpus/$name"
  mkdir -p "$corpus"
  echo "fuzz.sh: fuzz_$h for ${seconds} s on fuzz/corpus/$name" >&2
  # -timeout: one input may take at most 10 s; -rss_limit_mb: 2 GiB; -max_len: inputs up to
  # 64 KiB, enough for every construct of both formats.
  "$build_dir/fuzz/fuzz_$h" "$corpus" "fuzz/corpus/$name" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -artifact_prefix="$build_dir/artifacts/" -print_final_stats=1 2>"$build_dir/fuzz_$h.log" || {
    tail -n 60 "$build_dir/fuzz_$h.log" >&2
    echo "fuzz.sh: fuzz_$h FAILED; the input is in $build_dir/artifacts/" >&2
    exit 1
  }
  grep -E "^(#[0-9]+ *DONE|stat::number_of_executed_units|stat::peak_rss_mb)" "$build_dir/fuzz_$h.log" >&2 || true
done
echo "fuzz.sh: no crash, leak or timeout in ${harnesses[*]}" >&2
