#!/usr/bin/env bash
# Live web view in headless Chromium. Starts jointflow-fitter, jointflow-fusion and
# jointflow-webview (--port 0: the port it picked is read from --port-file) on DDS domain 52, then:
#   1. negative control: the page is opened with no gateway running (no data) for 6 s; it must be
#      connected but report fewer than 100 updates and fewer than 100 points drawn, so the checks
#      of step 2 can fail at all;
#   2. a simulated gateway runs in real time (100 Hz) and the page is opened for 12 s; from the
#      rendered DOM (#jf-stats, the counters the page keeps in window.jfStats): connected, at least
#      100 live updates, a uPlot canvas, draws > 0 and at least 100 finite points drawn; the
#      screenshot is not blank (jf_png_check, same thresholds as the eval plots test); the server's
#      /status, read while the page is open, shows at least one client and at least 100 angles;
#      the developer counter line (#jf-stats) is not in the text a user sees;
#   3. a page opened late (?debug=1) gets the parameter markers from before it connected (at least
#      2), draws no two markers with the same label, and shows the counter line.
# Every process started is stopped with SIGINT (clean DDS shutdown) and no Fast DDS shared-memory
# segment of domain 52 may be left behind.
#
# How the page is observed: headless `--dump-dom` / `--screenshot` act at the load event, before
# the live stream delivers anything, and `--virtual-time-budget` never expires while the
# Server-Sent-Events request stays open (tried: chromium hung until killed). So cdp_observe.cjs
# drives Chromium over the DevTools protocol on --remote-debugging-pipe (Node built-ins only; Node
# 20 has no WebSocket client), lets the page run in real time for a fixed time, then saves the
# rendered DOM (document.documentElement.outerHTML, what --dump-dom prints) and a screenshot.
# The same fixed time is used whether or not data flow, so the negative control is comparable.
#
# Exit 77 (ctest SKIP) when chromium or node is not installed, or when uPlot cannot be installed
# because the npm registry cannot be reached (scripts/install-web-deps.sh exit 3).
# Usage: webview_browser_test.sh BIN_DIR CONFIG PNG_CHECK WORK_DIR SOURCE_DIR DEPS_DIR
set -u
BIN=$1 CONFIG=$2 PNG_CHECK=$3 WORK=$4 SRC=$5 DEPS=$6
DOMAIN=52

CHROMIUM=$(command -v chromium || true)
[ -n "$CHROMIUM" ] || { echo "SKIP: chromium is not installed (apt-get install chromium)"; exit 77; }
command -v node >/dev/null || { echo "SKIP: node is not installed (it drives chromium)"; exit 77; }
bash "$SRC/scripts/install-web-deps.sh" "$DEPS"
case $? in
  0) ;;
  3) echo "SKIP: uPlot is not installed and cannot be (npm or the npm registry unavailable)"; exit 77 ;;
  *) echo "FAIL: scripts/install-web-deps.sh failed"; exit 1 ;;
esac
ASSETS=$DEPS/node_modules/uplot/dist

rm -rf "$WORK" && mkdir -p "$WORK" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# Fast DDS port segments of our domain: fastrtps_port<P> with P in [7400 + 250 d, 7400 + 250 (d+1)).
shm_of_domain() {
  local f p lo=$((7400 + 250 * DOMAIN)) hi=$((7400 + 250 * (DOMAIN + 1)))
  for f in /dev/shm/fastrtps_port* /dev/shm/sem.fastrtps_port*; do
    [ -e "$f" ] || continue
    p=${f##*fastrtps_port}
    p=${p%%_*}
    [ "$p" -ge "$lo" ] && [ "$p" -lt "$hi" ] && echo "$f"
  done | sort
}
shm_of_domain >"$WORK/shm_before.txt"

pids=()
names=()
start() {  # NAME EXE ARGS...
  local name=$1; shift
  "$@" >"$WORK/$name.log" 2>&1 &
  pids+=($!)
  names+=("$name")
}
# SIGINT to every process still running, then wait up to 15 s each; SIGKILL only as a last resort
# (reported: it would leave shared memory behind).
stop_all() {
  local i p n
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null; done
  for i in "${!pids[@]}"; do
    p=${pids[$i]}
    for n in $(seq 150); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    if kill -0 "$p" 2>/dev/null; then
      echo "FAIL: ${names[$i]} did not stop on SIGINT"
      kill -KILL "$p" 2>/dev/null
      failures=$((failures + 1))
    fi
    wait "$p" 2>/dev/null
  done
  pids=()
}
trap 'stop_all' EXIT

common=(-c "$CONFIG" --domain $DOMAIN)
start fitter "$BIN/jointflow-fitter" "${common[@]}" --log-level warn
start fusion "$BIN/jointflow-fusion" "${common[@]}" --log-level warn
start webview "$BIN/jointflow-webview" "${common[@]}" --log-level info --bind 127.0.0.1 --port 0 \
  --port-file "$WORK/port" --assets "$ASSETS"
for _ in $(seq 200); do [ -s "$WORK/port" ] && break; sleep 0.1; done
PORT=$(cat "$WORK/port" 2>/dev/null)
if [ -z "$PORT" ]; then
  echo "FAIL: jointflow-webview did not report its port"
  cat "$WORK"/*.log
  exit 1
fi
URL="http://127.0.0.1:$PORT/"
echo "web view on $URL"

observe() {  # NAME MS [QUERY]: opens the page (URL + QUERY) for MS ms; leaves NAME.dom.html,
             # NAME.text.txt, NAME.png, NAME.status.json
  node "$SRC/tests/browser/cdp_observe.cjs" "$CHROMIUM" "$URL${3:-}" "$2" "$WORK/$1" "$WORK/profile-$1" \
    "${URL}status" >"$WORK/$1.observe.log" 2>&1
  local rc=$?
  rm -rf "$WORK/profile-$1"
  tail -n 1 "$WORK/$1.observe.log"
  return $rc
}
# The page's counters as rendered in the DOM: "connected=1 updates=812 ..." in #jf-stats (hidden
# from users unless ?debug=1, but always in the DOM).
stat_of() {  # DOM KEY
  grep -o 'id="jf-stats"[^>]*>[^<]*' "$1" | sed 's/^id="jf-stats"[^>]*>/ /' | sed -n "s/.* $2=\([^ ]*\).*/\1/p"
}
status_of() {  # STATUS_JSON EXPR (JavaScript on s)
  node -e 'const s = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8")); console.log(eval(process.argv[2]))' "$1" "$2"
}
num() { case $1 in '' | *[!0-9]*) echo -1 ;; *) echo "$1" ;; esac; }

# 1. Negative control: no gateway, no data.
if observe nodata 6000; then
  D=$WORK/nodata.dom.html
  c=$(num "$(stat_of "$D" connected)") u=$(num "$(stat_of "$D" updates)") pt=$(num "$(stat_of "$D" points)")
  echo "no data: connected=$c updates=$u points=$pt"
  [ "$c" -eq 1 ] || fail "no data: the page did not connect (connected=$c)"
  [ "$u" -ge 0 ] && [ "$u" -lt 100 ] || fail "no data: updates=$u, expected fewer than 100 without a gateway"
  [ "$pt" -ge 0 ] && [ "$pt" -lt 100 ] || fail "no data: points=$pt, expected fewer than 100 without a gateway"
else
  fail "no data: chromium run failed (see $WORK/nodata.observe.log)"
fi

# 2. Live data from a simulated gateway in real time.
start gateway timeout 90 "$BIN/jointflow-gateway" "${common[@]}" --sim --sim-duration 60 --rate 1 --log-level warn
if observe live 12000; then
  D=$WORK/live.dom.html
  c=$(num "$(stat_of "$D" connected)") u=$(num "$(stat_of "$D" updates)") pt=$(num "$(stat_of "$D" points)")
  dr=$(num "$(stat_of "$D" drawn)") ch=$(num "$(stat_of "$D" charts)") pa=$(num "$(stat_of "$D" params)")
  mk=$(num "$(stat_of "$D" markers)") lib=$(stat_of "$D" chartlib)
  echo "live: connected=$c updates=$u points=$pt drawn=$dr charts=$ch params=$pa markers=$mk chartlib=$lib"
  [ "$c" -eq 1 ] || fail "live: the page is not connected (connected=$c)"
  [ "$u" -ge 100 ] || fail "live: only $u updates received (>= 100 expected)"
  [ "$lib" = ok ] || fail "live: chart library not loaded (chartlib=$lib)"
  [ "$ch" -ge 1 ] || fail "live: no chart created"
  grep -q '<canvas' "$D" || fail "live: no <canvas> in the DOM"
  grep -q 'class="uplot' "$D" || fail "live: no uPlot chart in the DOM"
  [ "$dr" -gt 0 ] || fail "live: the chart was never drawn"
  [ "$pt" -ge 100 ] || fail "live: only $pt points drawn (>= 100 expected)"
  "$PNG_CHECK" "$WORK/live.png" --width 1200 --height 800 --min-ink 0.05 --min-colors 16 ||
    fail "live: the screenshot looks blank ($WORK/live.png)"
  if [ -s "$WORK/live.status.json" ]; then
    mc=$(num "$(status_of "$WORK/live.status.json" s.max_clients)")
    at=$(num "$(status_of "$WORK/live.status.json" s.last.angles_total)")
    echo "server /status while the page was open: max clients=$mc angles_total=$at"
    [ "$mc" -ge 1 ] || fail "server: /status never showed a client"
    [ "$at" -ge 100 ] || fail "server: /status shows only $at angles"
  else
    fail "server: /status could not be read (see $WORK/live.observe.log)"
  fi
  # The developer counter line is not shown to users (issue 11, 5): not in the visible text.
  grep -q 'chartlib=' "$WORK/live.text.txt" && fail "live: the developer counter line is visible to users"
  grep -q 'updates received' "$WORK/live.text.txt" || fail "live: the status line is not visible (text check broken?)"
else
  fail "live: chromium run failed (see $WORK/live.observe.log)"
fi

# 3. A page that connects late (the gateway has run ~13 s: markers at 5 s and 10 s) gets the
#    parameter markers from before it connected, not only the angle history; no two drawn
#    markers read the same. With ?debug=1 the counter line is shown.
if observe late 4000 "?debug=1"; then
  D=$WORK/late.dom.html
  hm=$(num "$(stat_of "$D" history_markers)") mk=$(num "$(stat_of "$D" markers)") dl=$(num "$(stat_of "$D" dup_labels)")
  h=$(num "$(stat_of "$D" history)")
  echo "late: history=$h history_markers=$hm markers=$mk dup_labels=$dl"
  [ "$h" -ge 500 ] || fail "late: only $h angles of history"
  [ "$hm" -ge 2 ] || fail "late: only $hm markers from before the page connected (>= 2 expected)"
  [ "$mk" -ge 2 ] || fail "late: only $mk markers drawn (>= 2 expected)"
  [ "$dl" -eq 0 ] || fail "late: $dl drawn markers share a label"
  grep -q 'chartlib=ok' "$WORK/late.text.txt" || fail "late: ?debug=1 does not show the counter line"
else
  fail "late: chromium run failed (see $WORK/late.observe.log)"
fi

stop_all
trap - EXIT
sleep 0.2
shm_of_domain >"$WORK/shm_after.txt"
left=$(comm -13 "$WORK/shm_before.txt" "$WORK/shm_after.txt")
[ -z "$left" ] || fail "shared-memory segments left behind: $left"

if [ "$failures" -ne 0 ]; then
  for f in "$WORK"/{fitter,fusion,webview,gateway}.log "$WORK"/*.observe.log; do
    [ -f "$f" ] && { echo "----- $f"; tail -n 30 "$f"; }
  done
  echo "webview browser test: $failures failure(s); artefacts in $WORK"
  exit 1
fi
echo "webview browser test passed; artefacts in $WORK"
exit 0
