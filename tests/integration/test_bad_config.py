#!/usr/bin/env python3
"""Bad command lines and configs: --help, an unknown option, and configs each service refuses with
exit 2 and a message naming file:line:column and the field. One test per ctest entry:
test_bad_config.py <test>.
bad_input: no DDS data path (the services exit before joining a domain); runs once.
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo). DDS domain 47 (nominal: nothing joins it)."""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import BIN, check, main  # noqa: E402


def t_bad_input(run):
    exe = os.path.join(BIN, "jointflow-fitter")
    r = subprocess.run([exe, "--help"], capture_output=True, text=True, timeout=20)
    check(r.returncode == 0 and "--config" in r.stdout, "--help failed")
    r = subprocess.run([exe, "--no-such-option"], capture_output=True, text=True, timeout=20)
    check(r.returncode == 2, f"bad option: exit {r.returncode}, expected 2 (usage)")
    bad = run.path("bad.pbtxt")
    open(bad, "w").write('sensor { id: "a" }\nsensor { id: "b" }\njoint { id: "k" proximal: "a"\n  distal: "c" }\n')
    for exe_name in ("jointflow-gateway", "jointflow-fitter", "jointflow-fusion"):
        r = subprocess.run([os.path.join(BIN, exe_name), "-c", bad], capture_output=True, text=True, timeout=20)
        check(r.returncode == 2, f"{exe_name}: exit {r.returncode} on a bad config")
        check(f"{bad}:4:3: joint[0].distal: unknown sensor 'c'" in r.stderr, f"{exe_name}: message {r.stderr!r}")
    # A fusion constant out of range: the core's range, reported at the field's own position.
    open(bad, "w").write('sensor { id: "a" }\nsensor { id: "b" }\njoint { id: "k" proximal: "a" distal: "b" }\n'
                         'fusion {\n  acc_smoothing_s: 9\n}\n')
    r = subprocess.run([os.path.join(BIN, "jointflow-fusion"), "-c", bad], capture_output=True, text=True, timeout=20)
    check(r.returncode == 2 and f"{bad}:5:3: fusion.acc_smoothing_s must be in [0, 5] s (got 9)" in r.stderr,
          f"fusion config range message {r.stderr!r}")
    # dds.security: a missing file is named with its line and field; a block without a required
    # field names the block.
    open(bad, "w").write('sensor { id: "a" }\nsensor { id: "b" }\njoint { id: "k" proximal: "a" distal: "b" }\n'
                         'dds { security {\n  identity_ca: "nope/ca.pem"\n} }\n')
    r = subprocess.run([exe, "-c", bad], capture_output=True, text=True, timeout=20)
    check(r.returncode == 2 and f"{bad}:4:7: dds.security.identity_certificate: required when dds.security is set"
          in r.stderr, f"security config message {r.stderr!r}")
    open(bad, "w").write('sensor { id: "a" }\nsensor { id: "b" }\njoint { id: "k" proximal: "a" distal: "b" }\n'
                         'dds { security {\n  identity_ca: "nope/ca.pem" identity_certificate: "c" private_key: "k"\n'
                         '  governance: "g" permissions: "p" } }\n')
    r = subprocess.run([exe, "-c", bad], capture_output=True, text=True, timeout=20)
    check(r.returncode == 2 and f"{bad}:5:3: dds.security.identity_ca: no such file '{run.path('nope/ca.pem')}'"
          in r.stderr, f"security file message {r.stderr!r}")
    open(bad, "w").write('sensor { id: "a" }\nsensor { idd: "b" }\n')
    r = subprocess.run([exe, "-c", bad], capture_output=True, text=True, timeout=20)
    check(r.returncode == 2 and f"{bad}:2:" in r.stderr and "idd" in r.stderr, f"syntax error message {r.stderr!r}")


TESTS = {
    "bad_input": (t_bad_input, 47),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
