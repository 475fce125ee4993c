#!/usr/bin/env bash
# Issue 12's hostile inputs, each run by the release `versor verify` under `timeout 10` with
# its wall time and peak memory (GNU time), in one run on this machine:
#
#   engine/benches/hostile.sh
#
# Every input must end within 10 s and 2 GiB with a clean exit (0 verified, 1 not verified or
# undecided, 2 errors); the fast ones are also tests (tests/tests/errors.rs).
set -uo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -q -p versor-cli
versor="$PWD/target/release/versor"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

python3 - "$dir" "$PWD/engine/benches/triple-composition.versor" <<'PY'
import sys, os
d = sys.argv[1]
def w(name, text):
    open(os.path.join(d, name), "w").write(text)
w("constants.versor", "symbols x\n(C.1) (((10^60)^64)^64)^64 x = x\n")
w("cyclic5.versor", """symbols a b c d e
(H.1) assume a + b + c + d + e = 0
(H.2) assume a b + b c + c d + d e + e a = 0
(H.3) assume a b c + b c d + c d e + d e a + e a b = 0
(H.4) assume a b c d + b c d e + c d e a + d e a b + e a b c = 0
(H.5) assume a b c d e = 1
(C.1) a^5 + b^5 = 0
""")
v = [f"x{i}" for i in range(8)]
src = "symbols " + " ".join(v) + "\n"
k = 0
for h in range(1, 6):
    terms = []
    for i in range(8):
        for j in range(i, 8):
            k += 1
            terms.append(f"{(k * 7 + h) % 9 + 1} {v[i]} {v[j]}")
        terms.append(f"{(k * 5 + i) % 9 + 1} {v[i]}")
    src += f"(H.{h}) assume {' + '.join(terms)} = {h + 1}\n"
w("dense-quadrics.versor", src)
for n in (16, 17):
    syms = " ".join(f"a{i} b{i}" for i in range(n))
    prod = "".join(f"(a{i} + b{i})" for i in range(n))
    w(f"h-product-{n}.versor", f"symbols h {syms}\n(H.1) assume h = 0\n(C.1) h {prod} = 0\n")
# 300 copies of the triple composition's claim (0.2 s each).
triple = open(sys.argv[2]).read()
w("300-claims.versor", triple + "".join(f"(T.{i}) Ud Udᵀ = I\n" for i in range(2, 302)))
many = [f"s{i}" for i in range(32768)]
last = "(" + " + ".join(many[-400:]) + ")"
w("32768-symbols.versor", f"symbols {' '.join(many)}\n(C.1) {last} {last} = {last}²\n")
w("flat-sum.versor", "symbols a\n(C.1) " + " + ".join(["a"] * 20000) + " = 20000 a\n")
PY

printf '%-24s %8s %10s %5s  %s\n' input seconds "peak MB" exit "last line"
run() {
    local name=$1; shift
    /usr/bin/time -o "$dir/time" -f '%e %M' timeout 10 "$@" > "$dir/out" 2>&1
    local rc=$?
    local secs kb
    read -r secs kb < <(grep -E '^[0-9.]+ [0-9]+$' "$dir/time" | tail -1)
    printf '%-24s %8s %10s %5s  %s\n' "$name" "$secs" "$(( kb / 1024 ))" "$rc" "$(grep -v '^\s*$' "$dir/out" | tail -1 | cut -c1-90)"
}
for f in constants cyclic5 dense-quadrics h-product-16 h-product-17 300-claims flat-sum; do
    run "$f" "$versor" verify "$dir/$f.versor"
done
run "32768 symbols" "$versor" verify --limit max_symbols=32768 "$dir/32768-symbols.versor"
run "flat-sum, nesting 1024" "$versor" verify --limit max_nesting=1024 "$dir/flat-sum.versor"
run "100 MB on a pipe" sh -c "head -c 100000000 /dev/zero | $versor verify /dev/stdin"
