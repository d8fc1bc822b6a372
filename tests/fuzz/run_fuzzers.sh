#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz/harness) with clang and runs each for a short time
# over the committed corpus (tests/fuzz/corpus/{scene,sweep,frame,png,h5}). Any crash, sanitizer report,
# exception other than the input-error type, or broken invariant fails the run, and the input
# that caused it is kept under BUILD/artifacts-NAME/.
#
#   tests/fuzz/run_fuzzers.sh [--build DIR] [--seconds N | --runs N] [--only scene|sweep|frame|png|h5] [--build-only]
#
# --runs N bounds each fuzzer by a number of inputs from a fixed seed: the same commit explores the
# same inputs on any machine under any load (checked: two runs write the same log, less its speed
# figures), so ctest uses it. --seconds N (default 25) bounds it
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
  # With --runs the verdict must not depend on the machine, its load or its clock:
  # - a fixed seed (FUZZ_SEED=0 lets libFuzzer pick one for longer explorations);
  # - libFuzzer's per-input timeout (wall-clock seconds) is off; an input that never ends is a
  #   test that never ends, on every machine (ctest sets no time limit either);
  # - the memory bound is checked at every malloc, not by a thread sampling RSS once a second;
  # - no corpus reload every -reload seconds (it could read back an input since reduced away);
  # - no comparison operands as mutation words (-use_cmp=0): they include heap addresses, which
  #   differ between runs (two runs parted at input 9,254 over such a word);
  # - the seed inputs are handed over as a list in name order (-seed_inputs), not as a folder
  #   whose listing order depends on the file system (libFuzzer sorts them by size only, and
  #   inputs of one size then ran in readdir order);
  # - and, where the kernel allows it, without address-space randomisation (setarch -R): the
  #   harnesses' coverage depends on where memory lands (alignment branches in Eigen and the
  #   standard library), and two runs of one commit reached 1,903 and 1,896 edges on the same
  #   seed inputs before any mutation.
  # --seconds keeps a 10 s per-input timeout, the RSS limit and a folder corpus for explorations.
  launch=()
  if [[ -n $runs_limit ]]; then
    bound=(-runs="$runs_limit" -timeout=0 -rss_limit_mb=0 -malloc_limit_mb=2048 -reload=0 -use_cmp=0)
    bound_text="$runs_limit runs"
    seeds=$work.seeds
    (cd "$here/corpus/$target" && LC_ALL=C ls -1) | sed "s|^|$here/corpus/$target/|" | paste -sd, >"$seeds"
    bound+=(-seed_inputs=@"$seeds")
    corpus_dirs=("$work")
    if setarch "$(uname -m)" -R true 2>/dev/null; then
      launch=(setarch "$(uname -m)" -R)
    else
      echo "fuzz_$target: note: setarch -R is not allowed here: addresses are randomised, so the inputs explored can differ from run to run" >&2
    fi
  else
    bound=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048); bound_text="${seconds} s"
    corpus_dirs=("$work" "$here/corpus/$target")
  fi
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
  env "${env_options[@]}" "${launch[@]}" "$binary" "${options[@]}" "${corpus_dirs[@]}" >"$log" 2>&1 || status=$?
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
  rm -rf "$work" "$work.seeds"
done
echo "fuzz: $passed passed, $failed failed"
((failed == 0))
