#!/usr/bin/env bash
# One leg of a fuzz campaign (docs/fuzzing.md): runs a harness at the lowest CPU priority for a
# wall-clock budget, resuming from and growing the campaign's saved corpus, and appends what it did
# to the campaign log (harness, CPU seconds as the kernel counted them, executions, findings).
#
#   tests/fuzz/campaign.sh HARNESS SECONDS [--build DIR] [--store DIR]
#
# HARNESS is a fuzzer in DIR (default build-fuzz/, built by run_fuzzers.sh --build-only): scene or
# frame. The corpus lives in STORE/HARNESS/corpus (default /work/fuzz-campaign, kept between
# sessions); crashes go to STORE/HARNESS/findings/. The committed corpus (tests/fuzz/corpus) is
# read too, never written: a finding is copied there by hand once it is fixed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source_dir=$(cd "$here/../.." && pwd)
harness=${1:?harness (scene, frame)}
seconds=${2:?wall-clock seconds}
shift 2
build_dir=$source_dir/build-fuzz
store=${FUZZ_CAMPAIGN_STORE:-/work/fuzz-campaign}
while (($#)); do
  case $1 in
    --build) build_dir=$2; shift 2 ;;
    --store) store=$2; shift 2 ;;
    *) echo "campaign.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
binary=$build_dir/fuzz_$harness
[[ -x $binary ]] || { echo "campaign.sh: $binary does not exist (tests/fuzz/run_fuzzers.sh --build-only)" >&2; exit 2; }
mkdir -p "$store/$harness/corpus" "$store/$harness/findings"
log=$store/$harness/leg-$(date -u +%Y%m%dT%H%M%SZ).log
env_options=(ASAN_OPTIONS=detect_leaks=0)
# -fork keeps going after a finding (each crash is saved and the campaign continues); one job, so
# that one core stays free. -seed=0: a new seed each leg. libFuzzer's -timeout counts wall-clock
# seconds, and a leg at nice 19 beside a build can wait that long for the CPU: 60 s keeps such
# starved inputs from reading as hangs (re-run any timeout input alone before calling it one).
options=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 -seed=0 -max_total_time="$seconds"
  -timeout=60 -rss_limit_mb=2048 -malloc_limit_mb=2048 -detect_leaks=0 -print_final_stats=1
  -artifact_prefix="$store/$harness/findings/")
start=$(date -u +%FT%TZ)
commit=$(git -C "$source_dir" rev-parse --short HEAD) # the sources the harness was built from, at best
status=0
/usr/bin/time -f "cpu_seconds %U %S" -o "$log.time" \
  nice -n 19 env "${env_options[@]}" "$binary" "${options[@]}" "$store/$harness/corpus" "$here/corpus/$harness" \
  >"$log" 2>&1 || status=$?
cpu=$(awk '/cpu_seconds/ {print $2 + $3}' "$log.time")
execs=$(grep -o 'exec/s: [0-9]*\|execs: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
total_execs=$(grep -oE '#[0-9]+' "$log" | tail -1 | tr -d '#' || echo 0)
findings=$(find "$store/$harness/findings" -type f | wc -l)
printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$start" "$harness" "$seconds" "$cpu" "${total_execs:-0}" \
  "$findings" "$commit" >>"$store/campaign.tsv"
echo "campaign: $harness for ${seconds} s wall: ${cpu} CPU s, ${total_execs:-?} executions, $findings findings so far (exit $status, log $log)"
