#!/usr/bin/env bash
# Every es executable (tools and benchmarks) follows one CLI convention: a bad flag exits 2 with
# CLI11's message and the hint to run --help; --help exits 0. Usage: cli_bad_flags.sh BIN_DIR NAME...
set -u
bin_dir=$1
shift
failures=0
for name in "$@"; do
  exe="$bin_dir/$name"
  if [[ ! -x $exe ]]; then
    echo "FAIL $name: not built"; failures=$((failures + 1)); continue
  fi
  err=$("$exe" --no-such-flag 2>&1 >/dev/null)
  rc=$?
  if [[ $rc -ne 2 || $err != *"--help"* ]]; then
    echo "FAIL $name --no-such-flag: exit $rc, stderr: $err"; failures=$((failures + 1))
  fi
  "$exe" --help >/dev/null 2>&1
  rc=$?
  if [[ $rc -ne 0 ]]; then echo "FAIL $name --help: exit $rc"; failures=$((failures + 1)); fi
done
echo "$# executables checked, $failures failures"
[[ $failures -eq 0 ]]
