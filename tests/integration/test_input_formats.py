#!/usr/bin/env python3
"""The gateway's CSV source reads what people have (issue 11, section 1), with the real gateway,
fitter and fusion in lockstep:
    test_input_formats.py gateway_dialect   a recording rewritten with ';', decimal commas, other
        column names and time in ms, read through gateway.csv { time_unit columns }, gives exactly
        jointflow-offline's angles on the original file (domain 215).
    test_input_formats.py gateway_unit_message   a file in g without acc_unit is refused with what to
        write in the config (acc_unit: "g" in gateway.csv[0]), not a command-line option; the same
        through --csv names --acc-unit (domain 216).
    test_input_formats.py pipeline_default_args   deploy/run-pipeline.sh -- --rate 5: the default
        config with gateway options (it used to fail with "no config file '--'"); the gateway
        replays at rate 5 and angles come out; Ctrl-C (SIGINT) stops every service cleanly (the
        script's exit code is then 130). The default
        config's domain 0, inside a network namespace of its own (domain 217 is
        only this test's shared-memory check).
Env: JF_BIN_DIR, JF_SOURCE_DIR."""
import csv
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import BIN, DATA, SRC, check, main  # noqa: E402
from lockstep_fixture import check_lockstep_joint  # noqa: E402

REC = os.path.join(DATA, "openaxes_circle-100.csv")  # t with at most 3 decimals
OURS = ["t"] + [f"{k}_{s}_{a}" for s in "ts" for k in ("gyr", "acc") for a in "xyz"]


def their(c):
    return "Zeit" if c == "t" else c.replace("_", "").upper()


def ms_text(t):
    ip, _, fp = t.partition(".")
    check(len(fp) <= 3, f"time {t} has more than 3 decimals")
    return (ip + (fp + "000")[:3]).lstrip("0") or "0"


def t_gateway_dialect(run):
    with open(REC, newline="") as f:
        rows = list(csv.reader(f))
    ix = {n: i for i, n in enumerate(rows[0])}
    loc = run.path("export.csv")
    with open(loc, "w") as f:
        f.write(";".join(their(c) for c in OURS) + "\n")
        for r in rows[1:]:
            f.write(";".join([ms_text(r[ix["t"]])] + [r[ix[c]].replace(".", ",") for c in OURS[1:]]) + "\n")
    cols = ",".join(f"{c}={their(c)}" for c in OURS)
    gw = f'csv {{ path: "{loc}" t_sensor: "thigh" s_sensor: "shank" time_unit: "ms" columns: "{cols}" }}'
    cfg = run.config("LOCKSTEP", gateway=gw)
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg, "--exit-at-end")
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--exit-at-end", "--angles-out",
                       run.path("angles-{joint}.csv"))
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg)
    for p in (gateway, fitter, fusion):
        check(p.wait_exit(240) == 0, f"{p.name} failed:\n{p.text()[-2000:]}")
    # Compared with jointflow-offline on the ORIGINAL file: the dialect changes nothing.
    check_lockstep_joint(run, fitter, fusion, "knee", REC)


def t_gateway_unit_message(run):
    with open(REC, newline="") as f:
        rows = list(csv.reader(f))
    ix = {n: i for i, n in enumerate(rows[0])}
    g = run.path("in_g.csv")
    with open(g, "w") as f:
        f.write(",".join(rows[0]) + "\n")
        for r in rows[1:]:
            f.write(",".join(repr(float(v) / 9.80665) if n.startswith("acc") else v
                             for n, v in zip(rows[0], r)) + "\n")
    cfg = run.config("LOCKSTEP", gateway=f'csv {{ path: "{g}" t_sensor: "thigh" s_sensor: "shank" }}')
    gw = run.start("gateway", "jointflow-gateway", "-c", cfg)
    rc = gw.wait_exit(60)
    text = gw.text()
    check(rc not in (0, None), f"the gateway accepted accelerometers in g declared as m/s^2 (exit {rc})")
    want = f'pass acc_unit: "g" in {cfg}: gateway.csv[0]'
    check(text.count(want) == 2, f"expected the config fix for both sensors ({want!r}):\n{text[-2000:]}")
    check("--acc-unit" not in text and "CsvReadOptions" not in text and "--no-unit-check" not in text,
          f"names an option the gateway's config does not have:\n{text[-2000:]}")
    gw2 = run.start("gateway2", "jointflow-gateway", "-c", cfg, "--csv", g)
    rc = gw2.wait_exit(60)
    check(rc not in (0, None) and gw2.text().count("pass --acc-unit g") == 2,
          f"--csv should name --acc-unit (exit {rc}):\n{gw2.text()[-2000:]}")
    del ix


def t_pipeline_default_args(run):
    log_path = run.path("pipeline.log")
    env = dict(os.environ, JF_BIN=BIN, JF_PRINT_EVERY="25")
    with open(log_path, "w") as log:
        p = subprocess.Popen(["bash", os.path.join(SRC, "deploy", "run-pipeline.sh"), "--", "--rate", "5"],
                             stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True, cwd=run.work)
        deadline = time.time() + 90
        text = ""
        while time.time() < deadline and p.poll() is None:
            time.sleep(0.5)
            text = open(log_path).read()
            if text.count("[angle] joint=knee") >= 3:
                break
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
        try:
            rc = p.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            run.killed = True
            rc = None
    text = open(log_path).read()
    check("no config file" not in text, f"the '--' was taken for a config file:\n{text[-2000:]}")
    check("rate 5" in text, f"the gateway did not get --rate 5:\n{text[-2000:]}")
    check(text.count("[angle] joint=knee") >= 3, f"no angles:\n{text[-2000:]}")
    # Ctrl-C: the script exits 130 by design, after every service stopped cleanly (exit 0).
    check(rc == 130 and "exited with code" not in text, f"run-pipeline.sh exit {rc} after SIGINT:\n{text[-2000:]}")


if __name__ == "__main__":
    sys.exit(main({"gateway_dialect": (t_gateway_dialect, 215), "gateway_unit_message": (t_gateway_unit_message, 216),
                  "pipeline_default_args": (t_pipeline_default_args, 217)}))
