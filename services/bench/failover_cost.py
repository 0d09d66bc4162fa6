#!/usr/bin/env python3
"""CPU seconds of two fail-over fitters (strengths 10, 5) and the fusion over a 20 s live sim run at
100 Hz (from start to the gateway's end), once per config given: what the jointflow/params
liveliness assertions (every fitter_lease_ms / 4) cost. deploy/README.md, "Fitter fail-over".
    cd build && JF_BIN_DIR=$PWD/bin JF_IT_TRANSPORT=udp python3 ../services/bench/failover_cost.py \
        'live { fitter_failover: true }' 'live { fitter_failover: true fitter_lease_ms: 1000 }'
Uses the integration harness (tests/integration/harness.py) and DDS domain 163."""
import os
import sys
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "integration"))
import harness
from harness import Run

def cpu(pid):
    f = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(f[11]) + int(f[12])) / os.sysconf("SC_CLK_TCK")

def one(extra, dom):
    run = Run("cost", dom)
    cfg = run.config("LIVE", gateway="source: SOURCE_SIM rate: 1 sim { duration_s: 20 rate_hz: 100 }", extra=extra)
    a = run.start("a", "jointflow-fitter", "-c", cfg, "--strength", "10")
    b = run.start("b", "jointflow-fitter", "-c", cfg, "--strength", "5")
    f = run.start("fusion", "jointflow-fusion", "-c", cfg)
    a.wait_log("ready"); b.wait_log("ready"); f.wait_log("ready")
    g = run.start("gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "3")
    g.wait_exit(60)
    out = {n: cpu(p.p.pid) for n, p in (("primary", a), ("standby", b), ("fusion", f))}
    run.finish(True)
    return out

for extra in sys.argv[1:]:
    print(repr(extra), one(extra, 163))
