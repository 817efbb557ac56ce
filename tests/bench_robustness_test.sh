#!/usr/bin/env bash
# tools/bench-robustness end to end on the committed 300-scan intel slice (as its "corrected" log):
# a variant's runs paired against the defaults' with --against, and the errors of that option.
# usage: bench_robustness_test.sh TESTBED SOURCE_DIR
set -euo pipefail
testbed=$1
root=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/data" "$tmp/build/bin"
ln -s "$root/tests/data/intel-300/log" "$tmp/data/intel-corrected.log"
ln -s "$testbed" "$tmp/build/bin/testbed"
bench=("$root/tools/bench-robustness" --build "$tmp/build" --data "$tmp/data" --out "$tmp/out"
       --logs intel --noise bench --spacing 3 --sensor full --seeds 1,2 --threads 1 --jobs 2
       --gmapping no)
fail() { echo "FAIL: $*" >&2; exit 1; }

# Pairing with a tag that has no runs yet: a message naming the folder and the fix, exit 1.
if "${bench[@]}" --tag variant --against base >"$tmp/err.txt" 2>&1; then
  fail "--against a tag with no runs succeeded"
fi
grep -q "no run in .*intel-bench-3-full-s1/base (run the same cells and seeds with --tag base" \
  "$tmp/err.txt" || fail "unclear error: $(cat "$tmp/err.txt")"
# A tag against itself is refused.
if "${bench[@]}" --tag base --against base >"$tmp/err.txt" 2>&1; then
  fail "--against its own tag succeeded"
fi
grep -q "needs our runs under another tag" "$tmp/err.txt" || fail "$(cat "$tmp/err.txt")"

"${bench[@]}" --tag base >/dev/null 2>&1 || fail "the defaults' runs"
# The same defaults under another tag: the filter is deterministic for a seed, so every pair is
# equal and the geometric mean is exactly 1.
"${bench[@]}" --tag again --against base >"$tmp/again.txt" 2>/dev/null || fail "again"
grep -q "paired summary: 1 cells x 2 seeds; B lower by over 10 % in 0 cells, higher by over 10 % in 0, within in 1;.* over 2 runs 1.000 (2 SE: 1.000 to 1.000)" \
  "$tmp/again.txt" || fail "a run paired with itself: $(grep paired "$tmp/again.txt")"
# A variant: the pairs are the two tags' own results, case by case.
"${bench[@]}" --tag variant --set match_beams=60 --against base --json "$tmp/rows.json" \
  >"$tmp/variant.txt" 2>/dev/null || fail "variant"
grep -q "paired against 'base' (A), run by run on the same cases; B = 'variant' (--set match_beams=60)" \
  "$tmp/variant.txt" || fail "header: $(cat "$tmp/variant.txt")"
python3 - "$tmp" <<'PY'
import json, math, os, sys
tmp = sys.argv[1]
rows = json.load(open(os.path.join(tmp, "rows.json")))["against"]
ate = lambda tag, s: json.load(open(os.path.join(
    tmp, "out", "cases", "intel-bench-3-full-s%d" % s, tag, "eval.json")))["ate_rmse_m"]
row = rows["rows"][0]
assert row["a_ate_m"] == [ate("base", 1), ate("base", 2)], row
assert row["b_ate_m"] == [ate("variant", 1), ate("variant", 2)], row
g = math.exp(sum(math.log(b / a) for a, b in zip(row["a_ate_m"], row["b_ate_m"])) / 2)
assert abs(rows["summary"]["geo_mean_ratio"] - g) < 1e-12, (rows["summary"], g)
assert row["a_ate_m"] != row["b_ate_m"], "match_beams=60 changed nothing"
PY
echo "bench-robustness --against: ok"
