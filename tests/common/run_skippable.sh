#!/usr/bin/env bash
# Runs a test command whose skips (missing ../shared data) are appended to a
# marker file (MVFIT_SKIP_MARKER) rather than shown in its exit status - cargo
# test and the C# runner. Exits with the command's status if it failed, else 77
# (ctest: "Skipped", SKIP_RETURN_CODE) if anything was skipped, else 0.
#   run_skippable.sh MARKER COMMAND [ARGS...]
set -u
marker="$1"
shift
rm -f "$marker"
export MVFIT_SKIP_MARKER="$marker"
"$@"
rc=$?
if [ "$rc" -ne 0 ]; then exit "$rc"; fi
if [ -s "$marker" ]; then
  echo "skipped (exit 77: ctest reports Skipped):"
  cat "$marker"
  exit 77
fi
exit 0
