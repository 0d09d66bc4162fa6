#!/usr/bin/env python3
"""deploy/systemd units (issue 9, section 4): they parse (systemd-analyze verify, on copies whose
ExecStart points at the built executables; without systemd-analyze, a check of the keys), and the
stop they describe is clean: each service, started as its unit starts it, given the unit's
KillSignal, exits 0 well within TimeoutStopSec and leaves no shared-memory segment behind.
    test_systemd_units.py systemd_units
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo)."""
import configparser
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import BIN, SRC, TestFailure, check, main  # noqa: E402

UNITS = os.path.join(SRC, "deploy", "systemd")
SERVICES = ("gateway", "fitter", "fusion")
REQUIRED = ("ExecStart", "KillSignal", "KillMode", "TimeoutStopSec")


def read_unit(path):
    cp = configparser.ConfigParser(strict=False, interpolation=None, delimiters=("=",))
    cp.optionxform = str  # systemd keys are case-sensitive
    with open(path) as f:
        cp.read_file(f)
    return cp


def t_systemd_units(run):
    files = sorted(os.listdir(UNITS))
    expected = [f"jointflow-{s}@.service" for s in SERVICES] + ["jointflow-discovery-server.service"]
    check(sorted(expected) == files, f"deploy/systemd holds {files}, expected {sorted(expected)}")
    units = {f: read_unit(os.path.join(UNITS, f)) for f in files}
    for f, u in units.items():
        for k in REQUIRED:
            check(u.has_option("Service", k), f"{f}: no {k}")
        check(u.get("Service", "KillMode") == "mixed", f"{f}: KillMode must be mixed (one signal to the main process)")
        check(int(u.get("Service", "TimeoutStopSec")) >= 10, f"{f}: TimeoutStopSec below the clean exit time + margin")
    check(units["jointflow-discovery-server.service"].get("Service", "KillSignal") == "SIGINT",
          "the discovery server stops cleanly only on SIGINT")
    # systemd-analyze verify on instantiated copies that run the built executables.
    copies = run.path("units")
    os.makedirs(copies)
    for f in files:
        text = open(os.path.join(UNITS, f)).read().replace("/usr/local/bin/", BIN.rstrip("/") + "/")
        open(os.path.join(copies, f.replace("@.", "@exo-1.")), "w").write(text)
    if shutil.which("systemd-analyze"):
        paths = [os.path.join(copies, f) for f in sorted(os.listdir(copies))]
        r = subprocess.run(["systemd-analyze", "verify", *paths], capture_output=True, text=True, timeout=60)
        ours = [ln for ln in (r.stdout + r.stderr).splitlines() if "jointflow" in ln]
        check(r.returncode == 0 and not ours, f"systemd-analyze verify: rc {r.returncode}\n" + "\n".join(ours))
        print(f"systemd-analyze verify: {len(paths)} units OK")
    else:
        print("systemd-analyze not installed: checked the keys only")
    # The stop each unit describes, for real.
    cfg = run.config("LIVE", gateway="source: SOURCE_SIM rate: 1 sim { duration_s: 600 rate_hz: 100 }")
    procs = {}
    for s in ("fitter", "fusion", "gateway"):
        u = units[f"jointflow-{s}@.service"]
        args = u.get("Service", "ExecStart").split()
        check(args[0] == f"/usr/local/bin/jointflow-{s}" and args[1:] == ["-c", "/etc/jointflow/%i.pbtxt"],
              f"{s}: unexpected ExecStart {args}")
        procs[s] = (run.start(s, f"jointflow-{s}", "-c", cfg), u)
    procs["fitter"][0].wait_log("ready")
    procs["fusion"][0].wait_log("ready")
    procs["fusion"][0].wait_log(r"\[received\] joint=knee", 30)  # the pipeline is really running
    for s, (p, u) in procs.items():
        sig = getattr(signal, u.get("Service", "KillSignal"))
        limit = int(u.get("Service", "TimeoutStopSec"))
        t0 = time.time()
        p.p.send_signal(sig)
        try:
            rc = p.p.wait(timeout=limit)
        except subprocess.TimeoutExpired:
            raise TestFailure(f"{s}: still running {limit} s (TimeoutStopSec) after {sig.name}")
        dt = time.time() - t0
        check(rc == 0, f"{s}: exit {rc} after {sig.name}:\n{p.text()[-1500:]}")
        check(dt < limit / 2, f"{s}: {dt:.1f} s to stop, more than half of TimeoutStopSec={limit}")
        print(f"{s}: {sig.name} -> exit 0 in {dt:.2f} s (TimeoutStopSec={limit})")
    # Run.finish checks that no shared-memory segment of this domain is left behind.


TESTS = {"systemd_units": (t_systemd_units, 135)}

if __name__ == "__main__":
    sys.exit(main(TESTS))
