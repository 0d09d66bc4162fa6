#!/usr/bin/env bash
# Opens every kind of jointflow-eval plot (timeline / Fig. 4, slip zoom / Fig. 8, sweep heatmaps /
# Figs. 5-7; each as .svg and as .html) in headless Chromium and checks that
#   - the screenshot is not blank (png_check: ink and colour count), and a blank page IS judged
#     blank (so the check can fail at all);
#   - the rendered DOM contains the axis labels, titles, legend entries and tick labels.
# Exit 77 (ctest SKIP_RETURN_CODE) only when chromium is not installed.
# Usage: eval_plots_browser_test.sh JOINTFLOW_EVAL MAKE_PLOT_FIXTURES PNG_CHECK WORK_DIR
set -u
EVAL=$1 FIXTURES=$2 PNG_CHECK=$3 WORK=$4

CHROMIUM=$(command -v chromium || true)
if [ -z "$CHROMIUM" ]; then
  echo "SKIP: chromium is not installed (apt-get install chromium)"
  exit 77
fi

rm -rf "$WORK" && mkdir -p "$WORK" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# One Chromium run with the project's fixed flag set and a fresh profile; $1 = output mode flag.
chromium_run() {
  local mode=$1 url=$2 log=$3 profile rc
  profile=$(mktemp -d "$WORK/profile.XXXXXX")
  timeout 120 "$CHROMIUM" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$profile" "$mode" --window-size=1200,800 "$url" 2>"$log"
  rc=$?
  rm -rf "$profile"
  return $rc
}

screenshot() {  # FILE PNG
  chromium_run "--screenshot=$2" "file://$1" "$2.log" >/dev/null
}

dump_dom() {  # FILE OUT
  chromium_run "--dump-dom" "file://$1" "$2.log" >"$2"
}

# Expects every remaining argument as literal text in the DOM dump $1.
expect_texts() {
  local dom=$1 name=$2; shift 2
  local t
  for t in "$@"; do
    grep -qF -- "$t" "$dom" || fail "$name: DOM lacks '$t'"
  done
  local n
  n=$(grep -o "<text" "$dom" | wc -l)
  [ "$n" -ge 20 ] || fail "$name: only $n <text> elements"
  grep -q "<svg" "$dom" || fail "$name: no <svg> in the DOM"
}

check_plot() {  # FILE NAME TEXT...
  local file=$1 name=$2; shift 2
  if [ ! -s "$file" ]; then
    fail "$name: $file was not written"
    return
  fi
  if ! screenshot "$file" "$WORK/$name.png"; then
    fail "$name: chromium screenshot failed (see $WORK/$name.png.log)"
  elif ! "$PNG_CHECK" "$WORK/$name.png" --width 1200 --height 800 --min-ink 0.05 --min-colors 16; then
    fail "$name: screenshot looks blank"
  fi
  if ! dump_dom "$file" "$WORK/$name.dom"; then
    fail "$name: chromium --dump-dom failed (see $WORK/$name.dom.log)"
  else
    expect_texts "$WORK/$name.dom" "$name" "$@"
  fi
}

"$FIXTURES" "$WORK" || { echo "FAIL: fixtures"; exit 1; }
cd "$WORK" || exit 1

# Negative control: a blank page must be judged blank.
printf '<!DOCTYPE html><html><body></body></html>\n' >blank.html
if screenshot "$WORK/blank.html" "$WORK/blank.png"; then
  if "$PNG_CHECK" "$WORK/blank.png" --min-ink 0.05 --min-colors 16 >/dev/null; then
    fail "png_check accepted a blank page"
  fi
else
  fail "chromium could not screenshot a blank page (see $WORK/blank.png.log)"
fi

TIMELINE_TEXTS=("time (s)" "joint angle (deg)" "error (deg)" "Joint angle vs reference"
                ">estimate, shifted by -5." "deg to the reference's zero<" ">reference<" "window boundary (fitted)" "window boundary (held)" "slip refit"
                "moving RMS error" ">20</text>" ">-40</text>" "event 20.00 s")
SLIP_TEXTS=("Slip at t = 20.00 s: recovered after" "time (s)" "joint angle (deg)" "error (deg)"
            "recovered +" "recovery threshold 5 deg" ">22</text>")
HEAT_TEXTS=("order (EKF iterations per window)" "window s_w (samples)" "j cost" "o cost" "Pearson r"
            "RMSE" "cost_j (rad/s)" "cost_o (m/s^2)" ">1000</text>" ">6</text>")

for ext in svg html; do
  "$EVAL" plot timeline angles.csv --ref ref.csv --params params.csv --events 20 --exclude-first 3 \
    -o "timeline.$ext" || fail "plot timeline .$ext exited $?"
  check_plot "$WORK/timeline.$ext" "timeline_$ext" "${TIMELINE_TEXTS[@]}"
  "$EVAL" plot slip angles.csv --ref ref.csv --params params.csv --event 20 --exclude-first 3 \
    -o "slip.$ext" || fail "plot slip .$ext exited $?"
  check_plot "$WORK/slip.$ext" "slip_$ext" "${SLIP_TEXTS[@]}"
  "$EVAL" plot heatmap sweep.csv -o "heatmap.$ext" || fail "plot heatmap .$ext exited $?"
  check_plot "$WORK/heatmap.$ext" "heatmap_$ext" "${HEAT_TEXTS[@]}"
done

# PNG output (issue 11, 5): -o FILE.png and --png FILE, rendered by the same Chromium; the PNG
# has the figure's size (timeline and slip 1150 x 740 px, two rows of heatmaps 1150 x 760 px)
# and is not blank.
check_png() {  # FILE NAME WIDTH HEIGHT
  if [ ! -s "$1" ]; then
    fail "$2: $1 was not written"
  elif ! "$PNG_CHECK" "$1" --width "$3" --height "$4" --min-ink 0.05 --min-colors 16; then
    fail "$2: $1 is not a $3 x $4 non-blank PNG"
  fi
}
"$EVAL" plot timeline angles.csv --ref ref.csv --params params.csv --events 20 --exclude-first 3 \
  -o timeline.png || fail "plot timeline -o .png exited $?"
check_png "$WORK/timeline.png" timeline_png 1150 740
"$EVAL" plot slip angles.csv --ref ref.csv --params params.csv --event 20 --exclude-first 3 \
  -o slip_also.svg --png slip.png || fail "plot slip --png exited $?"
check_png "$WORK/slip.png" slip_png 1150 740
[ -s slip_also.svg ] || fail "plot slip -o .svg --png: the .svg was not written"
"$EVAL" plot heatmap sweep.csv --png heatmap.png || fail "plot heatmap --png exited $?"
check_png "$WORK/heatmap.png" heatmap_png 1150 760
# Without Chromium: a clear error naming what to install, exit 1, no file.
JOINTFLOW_CHROMIUM=/nonexistent/chromium "$EVAL" plot heatmap sweep.csv -o nochromium.png 2>nochromium.err
rc=$?
[ "$rc" -eq 1 ] || fail "plot without chromium exited $rc, expected 1"
grep -q "PNG output needs Chromium" nochromium.err && grep -q "apt-get install chromium" nochromium.err ||
  fail "plot without chromium: unclear error: $(cat nochromium.err)"
[ ! -e nochromium.png ] || fail "plot without chromium left a file behind"

if [ "$failures" -ne 0 ]; then
  echo "eval plots browser test: $failures failure(s); artefacts in $WORK"
  exit 1
fi
echo "eval plots browser test: all 6 plots rendered with labels, 3 PNGs written; artefacts in $WORK"
exit 0
