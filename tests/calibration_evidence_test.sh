#!/usr/bin/env bash
# tools/calibration-evidence on a hand-made run: ten 0.25 m steps turning 0.1 rad each, the
# odometry exact, the scan's estimates 1 % long along and 1 % short in turn, stated sigmas 10 mm
# and 10 mrad (information 1e4). Expected: truth 1, evidence 1.01 and 0.99, the errors +2.5 mm and
# -1 mrad (-57.3 mdeg) with no scatter; and clear errors for a missing column or file.
# usage: calibration_evidence_test.sh SOURCE_DIR
set -euo pipefail
tool="$1/tools/calibration-evidence"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

run="$tmp/run"
mkdir -p "$run"
header="t,n_eff,translation_scale,rotation_scale,odometry_trans_m,odometry_turn_rad"
header+=",scan_along_m,scan_along_information,scan_turn_rad,scan_turn_information"
{
  echo "# t[s] x[m] y[m] theta[rad]"
  echo "0 0 0 0"
} >"$run/groundtruth.txt"
echo "$header" >"$run/updates.csv"
x=0; y=0; a=0
for k in 1 2 3 4 5 6 7 8 9 10; do
  # The true pose after a straight 0.25 m chord at heading a + 0.05, then the 0.1 rad turn.
  read -r x y a < <(python3 -c "import math; a=$a; print($x + 0.25 * math.cos(a + 0.05), $y + 0.25 * math.sin(a + 0.05), a + 0.1)")
  echo "$k $x $y $a" >>"$run/groundtruth.txt"
  echo "$k,30,1.001,0.999,0.25,0.1,0.2525,10000,0.099,10000" >>"$run/updates.csv"
done
out=$("$tool" "$run")
echo "$out"
grep -q "^10 updates with a true step in 1 run" <<<"$out" || fail "update count"
grep -Eq "^  10000-100000 +10 +1.00 +\+2.50 +0.00 +10.0 +-$" <<<"$out" || fail "along class"
grep -Eq "^  10000-100000 +10 +1.00 +-57.30 +0.00 +573.0 +-$" <<<"$out" || fail "turn class"
grep -q "translation scale: truth 1.0000, the evidence 1.0100 (+1.00 %), learnt 1.0010" \
  <<<"$out" || fail "translation scales"
grep -q "rotation scale: truth 1.0000, the evidence 0.9900 (-1.00 %), learnt 0.9990" \
  <<<"$out" || fail "rotation scales"

# A run written before the evidence columns: exit 2 naming the file, line and columns.
printf 't,n_eff\n1,30\n' >"$run/updates.csv"
if "$tool" "$run" >"$tmp/err.txt" 2>&1; then fail "old updates.csv accepted"; fi
grep -q "updates.csv:1: no column translation_scale" "$tmp/err.txt" || fail "$(cat "$tmp/err.txt")"
rm "$run/groundtruth.txt"
if "$tool" "$run" >"$tmp/err.txt" 2>&1; then fail "missing ground truth accepted"; fi
grep -q "cannot read .*groundtruth.txt" "$tmp/err.txt" || fail "$(cat "$tmp/err.txt")"
echo "calibration_evidence: ok"
