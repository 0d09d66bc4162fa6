#!/usr/bin/env python3
"""Two nodes: the gateway on one network namespace, fitter and fusion on another, joined by a veth
pair (UDP, unicast discovery). Needs root and iproute2; exits 77 (skipped) without them.
One test per ctest entry: test_two_nodes.py <test>.
two_nodes: lockstep output equals jointflow-offline bit for bit; node B received the IMU stream
  over the link (its interface's RX byte counter).
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo). DDS domain 50."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import check, main  # noqa: E402
from lockstep_fixture import REC, check_lockstep_joint  # noqa: E402


def t_two_nodes(run):
    # The gateway on one node, fitter and fusion on another, joined only by a network link (two
    # network namespaces and a veth pair, UDP only, unicast discovery): lockstep output must still
    # equal jointflow-offline bit for bit, and the IMU stream must have crossed the link.
    from netnodes import NetNodes
    nodes = NetNodes("n")
    try:
        nodes.up()
        gw = f'csv {{ path: "{REC}" t_sensor: "thigh" s_sensor: "shank" }}'
        cfg = [run.config("LOCKSTEP", gateway=gw, qos=nodes.profiles(run.path(f"node{i}.xml"), i),
                          profile="jointflow_node", name=f"node{i}.pbtxt") for i in (0, 1)]
        fitter = run.start("fitter", "jointflow-fitter", "-c", cfg[1], "--exit-at-end", prefix=nodes.prefix(1))
        fusion = run.start("fusion", "jointflow-fusion", "-c", cfg[1], "--exit-at-end",
                           "--angles-out", run.path("angles-{joint}.csv"), prefix=nodes.prefix(1))
        fitter.wait_log("ready")
        fusion.wait_log("ready")
        rx0 = nodes.rx_bytes(1)
        gateway = run.start("gateway", "jointflow-gateway", "-c", cfg[0], prefix=nodes.prefix(0))
        for p in (gateway, fitter, fusion):
            check(p.wait_exit(240) == 0, f"{p.name} failed:\n{p.text()[-2000:]}")
        rx = nodes.rx_bytes(1) - rx0
    finally:
        for p in run.procs:
            p.kill()
        nodes.down()
    check_lockstep_joint(run, fitter, fusion, "knee", REC)
    samples = 2 * (len(open(REC).read().splitlines()) - 1)
    check(rx > 100 * samples, f"node B received {rx} bytes over the link for {samples} IMU samples")
    print(f"{samples} IMU samples over the link ({rx / 1e6:.1f} MB received by node B); lockstep output "
          f"equals jointflow-offline")


TESTS = {
    "two_nodes": (t_two_nodes, 50),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
