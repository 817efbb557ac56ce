#!/usr/bin/env bash
# A sweep's index.html as a user opens it: runs a 2-run `testbed sweep` (3 s of the simulated
# restaurant at 320x240, particles 5 and 8), then loads its index.html in headless Chromium
# inside a small checking page (an iframe and a script, next to index.html) and requires the
# page to have loaded: its title, the comparison table and the table of every run with one row
# per run, and every report.png thumbnail decoded (complete, with a width). Chromium prints the
# checking page's DOM after the load (--dump-dom), where the script wrote what it found.
# Exit 0 pass, 1 fail, 77 skip (CTest SKIP_RETURN_CODE): Chromium not installed
# (tools/install-deps installs it) or `testbed run` missing. KEEP=1 keeps the temp dir.
# Usage: tests/sweep_html_chromium_test.sh TESTBED_BINARY SOURCE_DIR
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 TESTBED_BINARY SOURCE_DIR" >&2
  exit 2
fi
testbed=$1
source_dir=$2
say() { echo "sweep_html_chromium_test: $*" >&2; }
skip() { say "SKIP: $*"; exit 77; }
fail() { say "FAIL: $*"; exit 1; }

chromium=$(command -v chromium || command -v chromium-browser || true)
[[ -n $chromium ]] || skip "chromium not found: tools/install-deps installs it"
[[ -x $testbed ]] || fail "$testbed is not executable"
"$testbed" run --help >/dev/null 2>&1 || skip "$testbed has no 'run' command"

tmp=$(mktemp -d /tmp/sweep_html_chromium_test.XXXXXX)
cleanup() { [[ ${KEEP:-0} == 1 ]] && say "kept $tmp" || rm -rf "$tmp"; }
trap cleanup EXIT

cat > "$tmp/spec.yaml" <<EOF
name: html
scenarios: [$source_dir/scenarios/restaurant_loop.yaml]
seeds: [1]
duration: 3
set: {sim.camera.width: 320, sim.camera.height: 240, particles: [5, 8]}
EOF
# Exit 3 (an expectation of the scenario missed on a 3 s run) still writes every output.
status=0
"$testbed" sweep "$tmp/spec.yaml" --out "$tmp/sweep" --jobs 2 > "$tmp/sweep.log" 2>&1 || status=$?
[[ $status -eq 0 || $status -eq 3 ]] || fail "the sweep failed ($status): $(tail -3 "$tmp/sweep.log")"
[[ -f $tmp/sweep/index.html ]] || fail "no index.html"

# The checking page: once the window has loaded (its iframe and the iframe's images included),
# reads the iframe's document (file:// pages may read each other only with
# --allow-file-access-from-files) and writes what it found into its own body.
cat > "$tmp/sweep/check.html" <<'EOF'
<!DOCTYPE html>
<html><body><iframe id="f" src="index.html" width="1400" height="900"></iframe>
<pre id="out">not loaded</pre>
<script>
window.addEventListener('load', function () {
  var d = document.getElementById('f').contentDocument;
  var images = Array.prototype.slice.call(d.images);
  var decoded = images.filter(function (i) { return i.complete && i.naturalWidth > 0; });
  var tables = d.querySelectorAll('table');
  var rows = tables.length ? tables[tables.length - 1].querySelectorAll('tbody tr').length : 0;
  document.getElementById('out').textContent =
      'title=' + d.title + ';tables=' + tables.length + ';run_rows=' + rows +
      ';images=' + decoded.length + '/' + images.length +
      ';comparison=' + (d.body.textContent.indexOf('Each swept value against the first') >= 0);
});
</script></body></html>
EOF
dom=$(timeout 60 "$chromium" --headless --no-sandbox --disable-gpu --allow-file-access-from-files \
  --virtual-time-budget=10000 --dump-dom "file://$tmp/sweep/check.html" 2> "$tmp/chromium.log") ||
  fail "chromium failed: $(tail -3 "$tmp/chromium.log")"
found=$(grep -o '<pre id="out">[^<]*' <<< "$dom" | sed 's/.*>//' || true)
say "$found"
want='title=sweep html;tables=2;run_rows=2;images=2/2;comparison=true'
[[ $found == "$want" ]] || fail "expected '$want'"
say "PASS"
