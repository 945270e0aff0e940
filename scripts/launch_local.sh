#!/usr/bin/env bash
# Starts N ranks of one distributed opapack job on this machine (docs/scale.md) and waits for
# them. Every rank gets the same arguments plus --dist-world N --dist-rank R --dist-master
# 127.0.0.1:PORT. Rank 0 prints to this terminal; rank R > 0 logs to $OPAPACK_DIST_LOGS/rank-R.log
# (default: a fresh folder under /tmp). When a rank fails, the others are stopped and its exit
# code is returned.
#
#   scripts/launch_local.sh 2 eval --sequences 200 --workers 1 --out report.json
#   OPAPACK_DIST_PORT=29600 scripts/launch_local.sh 2 train --method opa --workers 1 --out runs/opa
set -euo pipefail

if [ $# -lt 2 ] || ! [[ "$1" =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: scripts/launch_local.sh N COMMAND [ARGS...]  (N ranks of 'opapack COMMAND ARGS...')" >&2
  exit 2
fi
world=$1
shift
here=$(cd "$(dirname "$0")/.." && pwd)
opapack=${OPAPACK_BIN:-$here/build/opapack}
if [ ! -x "$opapack" ]; then
  echo "launch_local.sh: no opapack program at $opapack (build it, or set OPAPACK_BIN)" >&2
  exit 2
fi
port=${OPAPACK_DIST_PORT:-29500}
logs=${OPAPACK_DIST_LOGS:-$(mktemp -d /tmp/opapack-ranks.XXXXXX)}
mkdir -p "$logs"

pids=()
stop_all() {
  for pid in "${pids[@]}"; do kill "$pid" 2> /dev/null || true; done
}
trap 'stop_all; exit 130' INT TERM

for ((rank = 0; rank < world; rank++)); do
  args=("$@" --dist-world "$world" --dist-rank "$rank" --dist-master "127.0.0.1:$port")
  if [ "$rank" -eq 0 ]; then
    "$opapack" "${args[@]}" &
  else
    "$opapack" "${args[@]}" > "$logs/rank-$rank.log" 2>&1 &
  fi
  pids+=($!)
done
[ "$world" -gt 1 ] && echo "launch_local.sh: ranks 1..$((world - 1)) log to $logs" >&2

# The first rank to fail stops the job; the others are waited for as they finish.
status=0
remaining=$world
while [ "$remaining" -gt 0 ]; do
  set +e
  wait -n
  code=$?
  set -e
  remaining=$((remaining - 1))
  if [ "$code" -ne 0 ] && [ "$status" -eq 0 ]; then
    status=$code
    echo "launch_local.sh: a rank exited with code $code; stopping the others (logs in $logs)" >&2
    stop_all
  fi
done
exit "$status"
