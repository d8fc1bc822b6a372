#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz/harness) with clang and runs each for a short time
# over the committed corpus (tests/fuzz/corpus/{scene,sweep,frame,png,h5}). Any crash, sanitizer report,
# exception other than the input-error type, or broken invariant fails the run, and the input
# that caused it is kept under BUILD/artifacts-NAME/.
#
#   tests/fuzz/run_fuzzers.sh [--build DIR] [--seconds N | --runs N] [--only scene|sweep|frame|png|h5] [--build-only]
#
# --runs N bounds each fuzzer by a number of inputs from a fixed seed: the same commit explores the
# same inputs on any machine under any load, so ctest uses it. --seconds N (default 25) bounds it
# by time instead, for explorations someone runs on purpose; how far it gets depends on the machine.
#
# Without clang++ or libFuzzer (Debian: clang, libclang-rt-14-dev; scripts/install-deps installs
# them) it fails with a banner saying so: a fuzz step that cannot run must not look like a pass.
# FUZZ_FRAME_LEAKS=1 also checks the frame reader for leaks (about 4x slower: Debian's VTK has
# leaks of its own that can only be suppressed with the slow unwinder, see lsan_suppressions.txt).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source_dir=$(cd "$here/../.." && pwd)
build_dir=$source_dir/build-fuzz
seconds=25
runs_limit=""
targets=(scene sweep frame png h5)
build_only=0
while (($#)); do
  case $1 in
    --build) build_dir=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --runs) runs_limit=$2; shift 2 ;;
    --only) targets=("$2"); shift 2 ;;
    --build-only) build_only=1; shift ;;
    *) echo "run_fuzzers.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done

banner() {
  echo "################################################################################" >&2
  echo "## FUZZ STEP FAILED: $1" >&2
  echo "## $2" >&2
  echo "################################################################################" >&2
}

if ((build_only)); then
  if ! command -v clang++ >/dev/null 2>&1; then
    banner "clang++ is not installed, the fuzzers cannot be built" \
      "install clang and libclang-rt-14-dev (scripts/install-deps does)"
    exit 1
  fi
  probe_dir=$(mktemp -d)
  trap 'rm -rf "$probe_dir"' EXIT
  printf 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }\n' >"$probe_dir/probe.cpp"
  if ! clang++ -fsanitize=fuzzer,address "$probe_dir/probe.cpp" -o "$probe_dir/probe" >"$probe_dir/log" 2>&1; then
    cat "$probe_dir/log" >&2
    banner "clang++ cannot link -fsanitize=fuzzer,address (libFuzzer runtime missing)" \
      "install libclang-rt-14-dev (scripts/install-deps does)"
    exit 1
  fi
  jobs=$(nproc 2>/dev/null || echo 2)
  cmake -S "$here/harness" -B "$build_dir" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE= >"$probe_dir/configure.log" 2>&1 ||
    { cat "$probe_dir/configure.log" >&2; banner "configuring the fuzzers failed" "see above"; exit 1; }
  cmake --build "$build_dir" -j"$jobs" >"$probe_dir/build.log" 2>&1 ||
    { tail -50 "$probe_dir/build.log" >&2; banner "building the fuzzers failed" "see above"; exit 1; }
  echo "fuzz: built fuzz_scene, fuzz_sweep, fuzz_frame, fuzz_png and fuzz_h5 in $build_dir with $(clang++ --version | head -1)"
  exit 0
fi

passed=0
failed=0
for target in "${targets[@]}"; do
  binary=$build_dir/fuzz_$target
  if [[ ! -x $binary ]]; then
    banner "$binary does not exist" "build it first: tests/fuzz/run_fuzzers.sh --build-only --build $build_dir"
    failed=$((failed + 1))
    continue
  fi
  # New inputs go to a scratch folder; the committed corpus is only read.
  work=$(mktemp -d)
  artifacts=$build_dir/artifacts-$target
  mkdir -p "$artifacts"
  log=$build_dir/fuzz_$target.log
  # A fixed seed: with --runs the CI run explores the same inputs in the same order every time;
  # FUZZ_SEED=0 lets libFuzzer pick one for longer explorations.
  # With --runs nothing in the verdict counts time: libFuzzer's per-input timeout (wall-clock
  # seconds, so a loaded machine could fail an input another passes) is off, and an input that
  # never ends is a test that never ends, on every machine (ctest sets no time limit either).
  # --seconds keeps a 10 s per-input timeout for explorations.
  # The memory bound too: the RSS limit is sampled by a thread once a second (whether it sees a
  # peak depends on timing), so --runs checks every malloc against the limit instead.
  if [[ -n $runs_limit ]]; then
    bound=(-runs="$runs_limit" -timeout=0 -rss_limit_mb=0 -malloc_limit_mb=2048); bound_text="$runs_limit runs"
  else bound=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048); bound_text="${seconds} s"; fi
  options=(-seed="${FUZZ_SEED:-1}" "${bound[@]}" -print_final_stats=1 -artifact_prefix="$artifacts/")
  env_options=()
  if [[ $target == frame || $target == h5 ]]; then
    if [[ ${FUZZ_FRAME_LEAKS:-0} == 1 ]]; then
      env_options=(ASAN_OPTIONS=fast_unwind_on_malloc=0 "LSAN_OPTIONS=suppressions=$here/harness/lsan_suppressions.txt")
    else
      env_options=(ASAN_OPTIONS=detect_leaks=0)
      options+=(-detect_leaks=0)
    fi
  fi
  status=0
  env "${env_options[@]}" "$binary" "${options[@]}" "$work" "$here/corpus/$target" >"$log" 2>&1 || status=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  coverage=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
  if ((status == 0)); then
    echo "fuzz_$target: passed, ${runs:-?} inputs (bound: $bound_text), $coverage (log: $log)"
    passed=$((passed + 1))
  else
    grep -E 'ERROR|SUMMARY|invariant|Assertion|terminate|runtime error' "$log" | head -20 >&2 || true
    banner "fuzz_$target found a bug (exit status $status)" "input kept in $artifacts/, full log $log"
    failed=$((failed + 1))
  fi
  rm -rf "$work"
done
echo "fuzz: $passed passed, $failed failed"
((failed == 0))
