#!/usr/bin/env bash
# Starts jointflow-fitter, jointflow-fusion and jointflow-gateway on this machine from one config
# and shows the angles as they come (the fusion logs one angle line per joint every N samples).
# Ctrl-C stops all three cleanly (SIGINT: DDS entities deleted, no /dev/shm segments left).
#
# Usage: deploy/run-pipeline.sh [--webview[=PORT]] [CONFIG] [-- extra gateway options]
#   deploy/run-pipeline.sh                           # simulator, live, real time (deploy/knee-sim.pbtxt)
#   deploy/run-pipeline.sh deploy/knee-recording.pbtxt   # bundled recording, lockstep
#   deploy/run-pipeline.sh deploy/knee-sim.pbtxt -- --rate 5
#   deploy/run-pipeline.sh -- --rate 5               # the default config, gateway at 5x
#   deploy/run-pipeline.sh --webview                 # also jointflow-webview: open http://127.0.0.1:8088/
# Env: JF_BIN (default build/bin), JF_PRINT_EVERY (default 25), JF_ANGLES_OUT (fusion --angles-out),
#      JF_LOG_LEVEL (default info), JF_SETTLE_S (default 1: seconds between starting the consumers
#      and the gateway).
# Signals: the first SIGINT/SIGTERM stops every service cleanly (one SIGINT each); a second is
# ignored (GNU timeout and terminals often deliver the same stop twice); a third makes the services
# exit at once, without cleanup.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
webview_port=""
case "${1:-}" in
  --webview) webview_port=8088; shift ;;
  --webview=*) webview_port="${1#--webview=}"; shift ;;
esac
# "--" right away means: the default config, then gateway options (run-pipeline.sh -- --rate 5).
if [ "${1:-}" = "--" ]; then
  cfg="$here/knee-sim.pbtxt"
else
  cfg="${1:-$here/knee-sim.pbtxt}"
  [ $# -gt 0 ] && shift
fi
[ "${1:-}" = "--" ] && shift
case "$cfg" in
  -*) echo "run-pipeline: '$cfg' is an option, not a config file; gateway options go after --" \
           "(deploy/run-pipeline.sh [CONFIG] -- $cfg ...)" >&2; exit 2 ;;
esac
bin="${JF_BIN:-$root/build/bin}"
for exe in jointflow-gateway jointflow-fitter jointflow-fusion; do
  [ -x "$bin/$exe" ] || { echo "run-pipeline: $bin/$exe not found (build first, or set JF_BIN)" >&2; exit 2; }
done
[ -f "$cfg" ] || { echo "run-pipeline: no config file '$cfg'" >&2; exit 2; }
if [ -n "$webview_port" ] && [ ! -x "$bin/jointflow-webview" ]; then
  echo "run-pipeline: $bin/jointflow-webview not found (needs libcpp-httplib-dev; build first)" >&2
  exit 2
fi
lvl="${JF_LOG_LEVEL:-info}"
fusion_args=(--print-every "${JF_PRINT_EVERY:-25}")
[ -n "${JF_ANGLES_OUT:-}" ] && fusion_args+=(--angles-out "$JF_ANGLES_OUT")
lockstep=0
grep -Eq '^[[:space:]]*mode:[[:space:]]*LOCKSTEP' "$cfg" && lockstep=1
# In lockstep the consumers exit after the end of the stream; live services run until Ctrl-C.
end_args=()
[ "$lockstep" = 1 ] && end_args=(--exit-at-end)

# Each service runs in its own process group (set -m while starting them), so a terminal's Ctrl-C
# or `timeout` (which signal the whole foreground process group) reach only this script, which
# forwards exactly one SIGINT to each service: a service never gets the signal twice.
# If any service fails, the others are stopped and this script exits with the failing code.
declare -A name_of=()   # pid -> program, for the processes still running
stopping=0
signals=0
wait_service() {  # wait_service PID: sets rc to its exit code; a signal arriving meanwhile does not cut it short
  local p=$1
  while :; do
    rc=0
    wait "$p" 2>/dev/null || rc=$?
    # A trapped signal ends `wait` early (code > 128) while the service still runs: wait again.
    if [ "$rc" -gt 128 ] && kill -0 "$p" 2>/dev/null; then continue; fi
    return 0
  done
}
stop_all() {  # one SIGINT to each service still running, then wait for all of them
  local p
  if [ "$stopping" = 0 ]; then
    stopping=1
    for p in "${!name_of[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  fi
  for p in "${!name_of[@]}"; do
    wait_service "$p"
    [ "$rc" = 0 ] || echo "run-pipeline: ${name_of[$p]} exited with code $rc" >&2
    unset "name_of[$p]"
  done
}
# GNU timeout signals this script and then its whole process group, and a terminal may add one:
# the same stop often arrives twice, microseconds apart, while the first one's handler is still
# forwarding. Bash runs the trap again, nested, at the next command; the nested run must neither
# forward again nor exit (an `exit` there abandoned the outer forwarding loop half way: the
# services not yet signalled ran on and the launcher waited for them for ever). So only the first
# signal stops; the second is ignored; a third (the operator insists) makes each service's own
# third-signal rule apply: it exits at once without cleanup.
on_signal() {
  # One command counts and reads: a nested run may start between any two commands, and a count
  # read back from the global after it would make both runs see 2 (and neither stop).
  local n=$((signals += 1))
  if [ "$n" = 1 ]; then
    echo "run-pipeline: stopping (one SIGINT to each service)" >&2
    stop_all
    exit 130
  elif [ "$n" = 3 ]; then
    echo "run-pipeline: third stop signal: the services exit at once, without cleanup" >&2
    local p
    for p in "${!name_of[@]}"; do kill -INT "$p" 2>/dev/null || true; done
    sleep 0.1  # two signals sent back to back would merge into one pending signal
    for p in "${!name_of[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  fi
}
trap on_signal INT TERM
trap stop_all EXIT
start() {  # start PROGRAM ARGS...: in the background, in a process group of its own
  set -m
  "$bin/$1" "${@:2}" &
  set +m
  name_of[$!]="$1"
  last_pid=$!
}

start jointflow-fitter -c "$cfg" --log-level warn "${end_args[@]}"
start jointflow-fusion -c "$cfg" --log-level "$lvl" "${fusion_args[@]}" "${end_args[@]}"
fusion_pid=$last_pid
if [ -n "$webview_port" ]; then  # loopback only; stops with the pipeline
  start jointflow-webview -c "$cfg" --log-level warn --bind 127.0.0.1 --port "$webview_port"
fi
sleep "${JF_SETTLE_S:-1}"  # let fitter and fusion subscribe (lockstep waits for them anyway)
gw_args=(); [ "$lockstep" = 0 ] && gw_args=(--wait-readers 2)
start jointflow-gateway -c "$cfg" --log-level "$lvl" "${gw_args[@]}" "$@"
gw_pid=$last_pid
# Lockstep ends when the fusion has written its last angle; live when the gateway's source ends
# (UDP: never, until Ctrl-C). Any process failing first ends the run with its exit code.
while [ "${#name_of[@]}" -gt 0 ]; do
  done_pid=""
  if wait -n -p done_pid "${!name_of[@]}"; then st=0; else st=$?; fi
  [ -n "${done_pid:-}" ] || continue  # interrupted by a signal (handled by on_signal)
  prog="${name_of[$done_pid]}"
  unset "name_of[$done_pid]"
  if [ "$st" != 0 ]; then
    echo "run-pipeline: $prog failed (exit code $st); stopping the others" >&2
    stop_all
    exit "$st"
  fi
  if [ "$lockstep" = 1 ] && [ "$done_pid" = "$fusion_pid" ]; then break; fi
  if [ "$lockstep" = 0 ] && [ "$done_pid" = "$gw_pid" ]; then sleep 1; break; fi
done
