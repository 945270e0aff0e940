#!/usr/bin/env bash
# Load test of the planning service: starts `opapack serve` on loopback, sends /v1/plan requests
# for a half-full 32 x 32 x 30 cm box and a buffer of 10 with wrk for a bounded time, and reports
# throughput, latency percentiles and the server's resident memory before and after.
#
#   scripts/loadtest.sh [--method hm] [--seconds 60] [--threads 2] [--connections 8] [--seed 1] [--out FILE]
#
# The box is the first half of the placements of a 100-object `hm` pack of subset `all` (seed
# --seed), the buffer the next 10 objects of that sequence. Results go to stdout and, with
# --out, to a JSON file (throughput in requests/s, latencies in ms, memory in KiB).
set -euo pipefail
cd "$(dirname "$0")/.."

method=hm seconds=60 threads=2 connections=8 seed=1 out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --method) method="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --connections) connections="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) echo "loadtest.sh: unknown option '$1' (see the header of scripts/loadtest.sh)" >&2; exit 2 ;;
  esac
done
command -v wrk > /dev/null || { echo "loadtest.sh: wrk is missing (scripts/install_deps.sh installs it)" >&2; exit 2; }
binary=build/opapack
[ -x "$binary" ] || { echo "loadtest.sh: $binary is missing; build first (README)" >&2; exit 2; }

work=$(mktemp -d)
server_pid=""
cleanup() {
  if [ -n "$server_pid" ]; then kill -TERM "$server_pid" 2> /dev/null || true; wait "$server_pid" 2> /dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

"$binary" serve --port 0 --threads "$threads" > "$work/serve.out" 2> "$work/serve.err" &
server_pid=$!
for _ in $(seq 1 600); do
  grep -q "listening on" "$work/serve.out" 2> /dev/null && break
  kill -0 "$server_pid" 2> /dev/null || { cat "$work/serve.err" >&2; exit 1; }
  sleep 0.1
done
url=$(grep -o "http://[0-9.]*:[0-9]*" "$work/serve.out" | head -n 1)
[ -n "$url" ] || { echo "loadtest.sh: the server did not start" >&2; exit 1; }

# The request: half the placements of a full pack in the box, the next ten objects buffered.
curl -sf -X POST "$url/v1/pack" -H 'Content-Type: application/json' \
  -d "{\"method\": \"hm\", \"subset\": \"all\", \"seed\": $seed, \"sequence_length\": 100}" > "$work/pack.json"
python3 - "$work/pack.json" "$method" > "$work/plan.json" << 'EOF'
import json, sys
pack = json.load(open(sys.argv[1]))
placements = pack["placements"]
half = len(placements) // 2
placed = [{"id": p["object"], "translation_m": p["pose"]["translation_m"], "quaternion_wxyz": p["pose"]["quaternion_wxyz"]} for p in placements[:half]]
# The buffer as the pack held it after `half` placements.
sequence = pack["sequence"]
buffer, following = sequence[:10], 10
for p in placements[:half]:
    buffer.remove(p["object"])
    if following < len(sequence):
        buffer.append(sequence[following])
        following += 1
print(json.dumps({"container_cm": [32, 32, 30], "method": sys.argv[2], "buffer": buffer, "placed": placed}))
EOF
reply=$(curl -s -X POST "$url/v1/plan" -H 'Content-Type: application/json' --data-binary "@$work/plan.json")
echo "$reply" | grep -q '"status":"ok"' || { echo "loadtest.sh: /v1/plan did not answer ok: $reply" >&2; exit 1; }
# One warm-up second, so that the model build and the policies' first leases are not measured.
cat > "$work/post.lua" << EOF
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
local file = io.open("$work/plan.json", "rb")
wrk.body = file:read("*a")
file:close()
EOF
wrk -t 1 -c 2 -d 1s -s "$work/post.lua" "$url/v1/plan" > /dev/null
rss_before=$(awk '/VmRSS/ {print $2}' "/proc/$server_pid/status")
wrk -t 2 -c "$connections" -d "${seconds}s" --latency -s "$work/post.lua" "$url/v1/plan" > "$work/wrk.txt"
rss_after=$(awk '/VmRSS/ {print $2}' "/proc/$server_pid/status")
cat "$work/wrk.txt"
python3 - "$work/wrk.txt" "$rss_before" "$rss_after" "$method" "$threads" "$connections" "$seconds" "$seed" "$(git rev-parse HEAD 2> /dev/null || echo unknown)" "$(hostname)" "$(nproc)" "$out" << 'EOF'
import json, re, sys
text = open(sys.argv[1]).read()
def ms(value, unit):
    return float(value) * {"us": 1e-3, "ms": 1.0, "s": 1e3}[unit]
percentiles = {p: ms(v, u) for p, v, u in re.findall(r"^\s+(50|75|90|99)%\s+([\d.]+)(us|ms|s)\s*$", text, re.M)}
rate = float(re.search(r"Requests/sec:\s+([\d.]+)", text).group(1))
errors = re.search(r"Non-2xx or 3xx responses:\s+(\d+)", text)
socket_errors = re.search(r"Socket errors:.*", text)
before, after = int(sys.argv[2]), int(sys.argv[3])
report = {
    "format": "opapack-loadtest", "version": 1,
    "endpoint": "/v1/plan", "method": sys.argv[4], "server_threads": int(sys.argv[5]), "connections": int(sys.argv[6]),
    "duration_s": float(sys.argv[7]), "seed": int(sys.argv[8]), "commit": sys.argv[9], "host": sys.argv[10], "cores": int(sys.argv[11]),
    "units": {"throughput": "requests/s", "latency": "ms", "memory": "KiB"},
    "throughput": rate, "latency_ms": {f"p{p}": v for p, v in sorted(percentiles.items())},
    "non_2xx": int(errors.group(1)) if errors else 0, "socket_errors": socket_errors.group(0) if socket_errors else "",
    "rss_before_kib": before, "rss_after_kib": after, "rss_growth": (after - before) / before,
}
print(f"{report['method']}: {rate:.0f} requests/s with {report['server_threads']} server threads, "
      f"p50 {percentiles.get('50', float('nan')):.2f} ms, p99 {percentiles.get('99', float('nan')):.2f} ms, "
      f"memory {before} -> {after} KiB ({100 * report['rss_growth']:+.1f}%), non-2xx {report['non_2xx']}")
if sys.argv[12]:
    with open(sys.argv[12], "w") as f:
        json.dump(report, f, indent=2)
        f.write("\n")
sys.exit(1 if report["non_2xx"] else 0)
EOF
