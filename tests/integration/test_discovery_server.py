#!/usr/bin/env python3
"""Discovery Server (issue 9, section 4): three network namespaces on a bridge, no multicast and
no initial peers: the Fast DDS discovery server (fast-discovery-server, from fastdds-tools) on
node 0, the gateway on node 1, fitter and fusion on node 2, every process a client of the server
(dds.discovery_server). The pipeline is started BEFORE the server and must not find itself until
the server is up (proof that discovery goes through it); then the lockstep output equals
jointflow-offline bit for bit and the IMU stream has crossed the bridge. Needs root, iproute2 with
bridge support and fast-discovery-server; skipped (77) without them.
    test_discovery_server.py discovery_server
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo)."""
import os
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import TestSkipped, check, main  # noqa: E402

from lockstep_fixture import REC, check_lockstep_joint  # noqa: E402

PORT = 11811


def t_discovery_server(run):
    from netnodes import NetStar
    server_exe = shutil.which("fast-discovery-server")
    if server_exe is None:
        raise TestSkipped("fast-discovery-server (fastdds-tools) is not installed")
    nodes = NetStar("d", 3)
    try:
        nodes.up()
        gw = f'csv {{ path: "{REC}" t_sensor: "thigh" s_sensor: "shank" }}'
        ds = f'discovery_server: "{nodes.addr[0]}:{PORT}" discovery_server_id: 0'
        cfg = {i: run.config("LOCKSTEP", gateway=gw, qos=nodes.profiles(run.path(f"node{i}.xml"), i),
                             profile="jointflow_node", dds_extra=ds, name=f"node{i}.pbtxt") for i in (1, 2)}
        fitter = run.start("fitter", "jointflow-fitter", "-c", cfg[2], "--exit-at-end", prefix=nodes.prefix(2))
        fusion = run.start("fusion", "jointflow-fusion", "-c", cfg[2], "--exit-at-end",
                           "--angles-out", run.path("angles-{joint}.csv"), prefix=nodes.prefix(2))
        fitter.wait_log("ready")
        fusion.wait_log("ready")
        gateway = run.start("gateway", "jointflow-gateway", "-c", cfg[1], prefix=nodes.prefix(1))
        gateway.wait_log(r"lockstep: waiting for", 20)
        for p in (gateway, fitter, fusion):
            check(f"client of the discovery server {nodes.addr[0]}:{PORT} (id 0)" in p.text(),
                  f"{p.name} is not a discovery-server client")
        # Without the server nobody finds anybody (no multicast, no initial peers).
        time.sleep(4.0)
        check("replaying" not in gateway.text() and gateway.p.poll() is None,
              f"the gateway found its consumers without a discovery server:\n{gateway.text()[-2000:]}")
        rx0 = nodes.rx_bytes(2)
        run.start("server", server_exe, "-i", "0", "-l", nodes.addr[0], "-p", str(PORT), prefix=nodes.prefix(0))
        t0 = time.time()
        gateway.wait_log(r"replaying \d+ rows", 30)
        found = time.time() - t0
        for p in (gateway, fitter, fusion):
            check(p.wait_exit(240) == 0, f"{p.name} failed:\n{p.text()[-2000:]}")
        rx = nodes.rx_bytes(2) - rx0
    finally:
        for p in run.procs:
            p.kill()
        run.killed = True  # the server is SIGKILLed too: clean up as an operator would
        nodes.down()
    check_lockstep_joint(run, fitter, fusion, "knee", REC)
    samples = 2 * (len(open(REC).read().splitlines()) - 1)
    check(rx > 100 * samples, f"node 2 received {rx} bytes over the bridge for {samples} IMU samples")
    print(f"matched {found:.1f} s after the server started; {samples} IMU samples over the bridge "
          f"({rx / 1e6:.1f} MB received by node 2); lockstep output equals jointflow-offline")


TESTS = {"discovery_server": (t_discovery_server, 134)}

if __name__ == "__main__":
    sys.exit(main(TESTS))
