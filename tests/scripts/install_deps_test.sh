#!/usr/bin/env bash
# scripts/install-deps against fake dpkg-query, apt-get and sudo (first on PATH; nothing is
# installed or removed): with python3-paraview installed and libvtk9-dev missing it prints one
# line naming the conflict and exits 2 before apt-get runs; a python3-paraview removed with its
# configuration kept does not count; when apt-get fails, apt's messages come first, then a
# perigran line naming the packages, and apt's status is the script's.
#
#   tests/scripts/install_deps_test.sh scripts/install-deps
#
# The fakes read FAKE_MISSING (the packages of perigran's list that are not installed),
# FAKE_PARAVIEW (python3-paraview: installed, config-files or absent) and FAKE_APT (fail-update,
# fail-install or ok); apt-get appends its arguments to $work/apt.log.
set -uo pipefail
script=$(cd "$(dirname "${1:?path of scripts/install-deps}")" && pwd)/$(basename "$1")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/bin"
cat >"$work/bin/dpkg-query" <<'FAKE'
#!/usr/bin/env bash
p=${!#}
if [[ $p == python3-paraview ]]; then
  case ${FAKE_PARAVIEW:-absent} in
    installed) printf 'install ok installed'; exit 0 ;;
    config-files) printf 'deinstall ok config-files'; exit 0 ;;
  esac
elif [[ " ${FAKE_MISSING:-} " != *" $p "* ]]; then
  printf 'install ok installed'
  exit 0
fi
echo "dpkg-query: no packages found matching $p" >&2
exit 1
FAKE
cat >"$work/bin/apt-get" <<'FAKE'
#!/usr/bin/env bash
echo "$*" >>"$FAKE_WORK/apt.log"
if [[ $1 == update && ${FAKE_APT:-ok} == fail-update ]]; then
  echo "E: The repository 'http://deb.debian.org/debian bookworm Release' does not have a Release file." >&2
  exit 100
fi
if [[ $1 == install && ${FAKE_APT:-ok} == fail-install ]]; then
  echo "The following packages have unmet dependencies:"
  echo " libvtk9-dev : Depends: libvtk9.1 (= 9.1.0+really9.1.0+dfsg2-5) but it is not going to be installed"
  echo "E: Unable to correct problems, you have held broken packages." >&2
  exit 100
fi
exit 0
FAKE
printf '#!/bin/sh\nexec "$@"\n' >"$work/bin/sudo"
chmod +x "$work/bin/"*
export FAKE_WORK=$work
fake_path=$work/bin:$PATH
for program in dpkg-query apt-get sudo; do
  if [[ $(PATH=$fake_path command -v "$program") != "$work/bin/$program" ]]; then
    echo "install_deps_test: the fake $program is not the one found on PATH; not running install-deps" >&2
    exit 1
  fi
done

failures=0
# run NAME EXPECTED_STATUS: runs install-deps with the FAKE_* settings of the caller's environment.
run() {
  rm -f "$work/apt.log"
  status=0
  PATH=$fake_path "$script" >"$work/out" 2>"$work/err" || status=$?
  if ((status != $2)); then
    echo "FAIL $1: exit status $status, expected $2; stderr:" >&2
    cat "$work/err" >&2
    failures=$((failures + 1))
    return 1
  fi
}
check() { # NAME CONDITION-DESCRIPTION COMMAND...
  local name=$1 what=$2
  shift 2
  if ! "$@"; then
    echo "FAIL $name: $what; stderr was:" >&2
    cat "$work/err" >&2
    failures=$((failures + 1))
  fi
}
# ok NAME TEXT: "ok: NAME: TEXT" when no check of this case failed.
ok() { ((failures == failures_before)) && echo "ok: $1: $2"; }
apt_not_called() { [[ ! -e $work/apt.log ]]; }
last_line_is() { [[ $(tail -n 1 "$work/err") == "$1" ]]; }

name="python3-paraview installed, libvtk9-dev missing"
failures_before=$failures
if FAKE_MISSING="libvtk9-dev" FAKE_PARAVIEW=installed run "$name" 2; then
  check "$name" "one line on stderr" test "$(wc -l <"$work/err")" -eq 1
  check "$name" "the line names the conflict and what to do" grep -q \
    "^perigran: python3-paraview is installed and conflicts with libvtk9-dev, which perigran builds with (Debian 12's packages exclude each other); remove python3-paraview (keep the paraview package for the GUI and pvbatch), or build in a container or chroot$" \
    "$work/err"
  check "$name" "apt-get was not called" apt_not_called
  ok "$name" "exit 2, $(cat "$work/err")"
fi

name="python3-paraview removed, its configuration kept; libvtk9-dev missing"
failures_before=$failures
if FAKE_MISSING="libvtk9-dev" FAKE_PARAVIEW=config-files run "$name" 0; then
  check "$name" "apt-get installs libvtk9-dev" grep -qx "install -y -qq --no-install-recommends libvtk9-dev" "$work/apt.log"
  ok "$name" "apt-get $(tail -n 1 "$work/apt.log")"
fi

name="python3-paraview and libvtk9-dev both installed, ffmpeg missing"
failures_before=$failures
if FAKE_MISSING="ffmpeg" FAKE_PARAVIEW=installed run "$name" 0; then
  check "$name" "apt-get installs ffmpeg" grep -qx "install -y -qq --no-install-recommends ffmpeg" "$work/apt.log"
  ok "$name" "apt-get $(tail -n 1 "$work/apt.log")"
fi

name="everything installed"
failures_before=$failures
if FAKE_MISSING="" FAKE_PARAVIEW=installed run "$name" 0; then
  check "$name" "nothing on stderr" test ! -s "$work/err"
  check "$name" "apt-get was not called" apt_not_called
  ok "$name" "exit 0, apt-get not called"
fi

name="apt-get install fails"
failures_before=$failures
if FAKE_MISSING="libvtk9-dev ffmpeg" FAKE_APT=fail-install run "$name" 100; then
  check "$name" "apt's messages are shown" grep -q "E: Unable to correct problems" "$work/err"
  check "$name" "apt's list of unmet dependencies is shown" grep -q "unmet dependencies" "$work/err"
  check "$name" "the last line names the packages" last_line_is \
    "perigran: apt-get install failed (status 100, see above) for: libvtk9-dev ffmpeg"
  ok "$name" "exit 100, last line: $(tail -n 1 "$work/err")"
fi

name="apt-get update fails"
failures_before=$failures
if FAKE_MISSING="ffmpeg" FAKE_APT=fail-update run "$name" 100; then
  check "$name" "apt's message is shown" grep -q "does not have a Release file" "$work/err"
  check "$name" "the last line names the packages" last_line_is \
    "perigran: apt-get update failed (status 100, see above); nothing installed of: ffmpeg"
  check "$name" "apt-get install was not called" test "$(grep -c '^install' "$work/apt.log")" -eq 0
  ok "$name" "exit 100, last line: $(tail -n 1 "$work/err")"
fi

if ((failures)); then
  echo "install_deps_test: $failures failures" >&2
  exit 1
fi
echo "install_deps_test: all cases passed"
