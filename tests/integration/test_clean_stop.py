#!/usr/bin/env python3
"""Clean stops (issue 9, section 2): a terminal's Ctrl-C or GNU timeout signals the whole process
group; deploy/run-pipeline.sh must not add a second signal, and a second signal must not skip a
service's clean shutdown (only a third does). Checked by the /dev/shm segments of the test's
domain: a process that skips its clean shutdown leaves them.
    test_clean_stop.py pipeline_timeout | double_signal
Env: JF_BIN_DIR, JF_SOURCE_DIR."""
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import BIN, SRC, check, kill_started_with, main, shm_segments  # noqa: E402

PIPELINE = os.path.join(SRC, "deploy", "run-pipeline.sh")


def t_pipeline_timeout(run):
    # Live simulator in real time: runs far longer than the timeout.
    cfg = run.config("LIVE", gateway="source: SOURCE_SIM rate: 1 sim { duration_s: 600 rate_hz: 100 }")
    log_path = run.path("pipeline.log")
    env = dict(os.environ, JF_BIN=BIN, JF_PRINT_EVERY="0")
    with open(log_path, "w") as log:
        # timeout in a session of its own (as from a terminal): it signals its whole process group.
        p = subprocess.Popen(["timeout", "-s", "INT", "8", "bash", PIPELINE, cfg], stdout=log,
                             stderr=subprocess.STDOUT, env=env, start_new_session=True)
        try:
            rc = p.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            kill_started_with(cfg)
            run.killed = True
            raise
    text = open(log_path).read()
    print(text[-2500:])
    check(rc == 124, f"timeout exit code {rc} (124 = the command was timed out)")
    check("ready" in text, "the pipeline never got ready")
    check("second stop signal" not in text and "third stop signal" not in text,
          "a service got more than one SIGINT (the launcher forwarded the group's signal again)")
    check("exited with code" not in text and "failed (exit code" not in text, "a service did not exit 0")
    n = text.count("shutting down (signal)")
    check(n == 2, f"{n} 'shutting down (signal)' lines (gateway and fusion log at info)")
    time.sleep(0.3)
    left = shm_segments(run.domain) - run.shm_before
    check(not left, f"/dev/shm segments left after the timeout: {sorted(left)}")


def stopping_gateway(run, name, cfg):
    """A gateway whose clean shutdown takes ~3 s: its reader (a fusion) is SIGSTOPped, so the
    gateway's exit waits (bounded) for acknowledgements. Signals sent back to back would merge
    into one pending signal; these arrive while the shutdown runs."""
    fusion = run.start(name + "-fusion", "jointflow-fusion", "-c", cfg)
    fusion.wait_log("ready")
    gateway = run.start(name + "-gateway", "jointflow-gateway", "-c", cfg, "--wait-readers", "1")
    gateway.wait_log("replaying", 30)
    time.sleep(1.0)
    fusion.p.send_signal(signal.SIGSTOP)
    return fusion, gateway


def t_double_signal(run):
    # A second SIGINT during the clean shutdown (group signal + a forwarded one) changes nothing.
    cfg = run.config("LIVE", gateway="source: SOURCE_SIM rate: 1 sim { duration_s: 600 rate_hz: 100 }")
    fusion, gateway = stopping_gateway(run, "two", cfg)
    gateway.p.send_signal(signal.SIGINT)
    gateway.wait_log("shutting down", 10)
    time.sleep(0.3)
    check(gateway.p.poll() is None, "the gateway's shutdown ended before the second signal (test setup)")
    gateway.p.send_signal(signal.SIGINT)
    rc = gateway.wait_exit(30)
    fusion.p.send_signal(signal.SIGCONT)
    check(rc == 0, f"gateway exited {rc} after two SIGINTs:\n{gateway.text()[-1500:]}")
    check("second stop signal: still shutting down cleanly" in gateway.text(), "the second signal was not seen")
    check(fusion.stop(20) == 0, "fusion did not stop cleanly")
    time.sleep(0.3)
    left = shm_segments(run.domain) - run.shm_before
    check(not left, f"/dev/shm segments left after two SIGINTs: {sorted(left)}")
    # A third signal: the operator insists; exit 130 at once (segments stay: cleaned by finish()).
    fusion3, gateway3 = stopping_gateway(run, "three", cfg)
    t0 = time.time()
    for _ in range(3):
        gateway3.p.send_signal(signal.SIGINT)
        time.sleep(0.3)
    rc = gateway3.wait_exit(10)
    dt = time.time() - t0
    fusion3.p.send_signal(signal.SIGCONT)
    check(rc == 130, f"three SIGINTs: exit code {rc}, expected 130")
    check("third stop signal" in gateway3.text(), "no message for the third signal")
    check(dt < 2.5, f"three SIGINTs: exited after {dt:.1f} s, not at once")
    run.killed = True
    print(f"two SIGINTs: clean exit 0, no segments; three: exit 130 after {dt:.2f} s")


TESTS = {
    "pipeline_timeout": (t_pipeline_timeout, 120),
    "double_signal": (t_double_signal, 121),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
