# Background processes of the MCAP shell tests (gateway, fitter, fusion, recorder); source it.
# Each started process logs to NAME.log and is killed when the script exits, whatever happens.
# (kill may find a process already gone, and fastdds may not be installed: cleanup, not checks.)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  command -v fastdds >/dev/null && fastdds shm clean >/dev/null 2>&1 || true
}
trap cleanup EXIT
start() {  # start NAME CMD...: background, log to NAME.log
  local name=$1; shift
  "$@" > "$name.log" 2>&1 &
  pids+=($!)
  echo $! > "$name.pid"
}
wait_log() {  # wait_log NAME PATTERN
  for _ in $(seq 1 300); do grep -q "$2" "$1.log" 2>/dev/null && return 0; sleep 0.1; done
  echo "timeout waiting for '$2' in $1.log"; cat "$1.log"; return 1
}
wait_exit() {  # wait_exit NAME: the process must exit 0 within 240 s
  local pid; pid=$(cat "$1.pid")
  for _ in $(seq 1 2400); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  wait "$pid" || { echo "$1 failed"; tail -20 "$1.log"; return 1; }
}
