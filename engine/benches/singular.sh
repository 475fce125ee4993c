#!/usr/bin/env bash
# Issue 12's triple composition side by side with Singular, in one run on this machine:
# `versor verify` (the whole replay, with and without reading the file being the only
# difference from the bench) against Singular's `std` + `reduce` of the same nine entries.
#
#   engine/benches/singular.sh [RUNS]
#
# Installs Singular from Debian's packages when it is missing and apt-get can; otherwise says
# so and measures versor alone. The criterion bench (`cargo bench -p versor-engine --bench
# engine -- triple`) splits versor's time between its checks and the independent re-check.
set -euo pipefail
cd "$(dirname "$0")/../.."
runs="${1:-10}"
here=engine/benches

if ! command -v Singular >/dev/null; then
    if command -v apt-get >/dev/null && [ "$(id -u)" = 0 ]; then
        echo "installing Singular (apt-get install singular)…" >&2
        apt-get install -y -qq singular >/dev/null 2>&1 || apt-get update -qq && apt-get install -y -qq singular >/dev/null 2>&1 || true
    fi
fi

cargo build --release -q -p versor-cli
versor=target/release/versor

# The best and the median of RUNS wall-clock times of a command, in milliseconds.
measure() {
    local times=() t0 t1
    for _ in $(seq "$runs"); do
        t0=$(date +%s%N)
        "$@" >/dev/null
        t1=$(date +%s%N)
        times+=($(( (t1 - t0) / 1000 )))
    done
    printf '%s\n' "${times[@]}" | sort -n | awk '{a[NR]=$1} END {printf "best %.1f ms, median %.1f ms\n", a[1]/1000, a[int((NR+1)/2)]/1000}'
}

"$versor" verify "$here/triple-composition.versor" | tail -1
echo "versor verify (release, re-check included): $(measure "$versor" verify "$here/triple-composition.versor")"
if command -v Singular >/dev/null; then
    Singular -q "$here/triple-composition.sing" | head -1
    echo "Singular $(dpkg-query -W -f='${Version}' singular 2>/dev/null || true) std + reduce: $(measure Singular -q "$here/triple-composition.sing")"
    echo "Singular starting and quitting:        $(measure Singular -q -c 'quit;')"
else
    echo "Singular is not installed and could not be installed here: skipped" >&2
fi
