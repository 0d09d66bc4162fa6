# Assertions shared by the MCAP shell tests; source it. Each one prints why it failed and returns 1,
# so it trips `set -e` (a negated command such as `! grep` never does).

fail() { echo "CHECK FAILED: $*" >&2; return 1; }

# expect_state FILE STATE: `jointflow-record info` output FILE says the file is STATE
# (complete / TRUNCATED / DAMAGED), matched as the whole word inside "(size, STATE)".
expect_state() {
  grep -qE "^file: .*, $2\)\$" "$1" || fail "$1: file state is not '$2': $(grep '^file:' "$1")"
}

# expect_no_gaps FILE: every sequence-accounted row of `jointflow-record info` output FILE (one per
# topic and key) has 0 gaps, 0 missing and no repeats, and there is at least one such row (an empty
# listing is not "no gaps").
expect_no_gaps() {
  awk '/ msgs  seq .* gaps / {
         rows++
         for (i = 1; i <= NF; i++) {
           if ($i == "gaps") g += $(i + 1)
           if ($i == "(missing") { m = $(i + 1); gsub(/[^0-9]/, "", m); miss += m }
         }
         if (/OUT OF ORDER/) bad++
       }
       END {
         if (rows == 0) { print "no sequence-accounted rows"; exit 1 }
         if (g + miss + bad > 0) { print g+0 " gaps, " miss+0 " missing, " bad+0 " out of order over " rows " rows"; exit 1 }
       }' "$1" >&2 || fail "$1: sequence gaps in the recording"
}

# expect_paused LOG MIN_S: the replay log reports at least MIN_S seconds paused for slow readers in
# some pass (the line is printed on every pass, at 0.0 s too, so its presence proves nothing).
expect_paused() {
  local s
  s=$(grep -oE '[0-9]+\.[0-9]+ s paused for slow readers' "$1" | awk '{ if ($1 > m) m = $1 } END { print m + 0 }')
  awk -v s="$s" -v min="$2" 'BEGIN { exit !(s >= min) }' || fail "$1: paused ${s} s, expected >= $2 s"
}
