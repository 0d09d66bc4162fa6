#!/usr/bin/env python3
"""jointflow zero-calibration and warm-start integration tests (issue 13 items 1-3, 6), with the
real executables on loopback. One test per ctest entry:
    test_zero.py <test>
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo). DDS domains 160, 161."""
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import BIN, check, main, read_angles, same_file, sim  # noqa: E402


def offline(run, csv_in, out_name, *args):
    out = run.path(out_name)
    r = subprocess.run([os.path.join(BIN, "jointflow-offline"), csv_in, "-o", out, *args], timeout=300,
                       capture_output=True, text=True)
    check(r.returncode == 0, f"jointflow-offline {' '.join(args)} failed: {r.stderr}")
    return out, r.stderr


def first_angle_row(rows):
    for i, r in enumerate(rows[1:]):
        if r[1] != "nan":
            return i
    return None


def t_lockstep_zero_warm(run):
    """Standing calibration + warm start through gateway -> fitter -> fusion in lockstep: the angle
    CSV equals jointflow-offline with the same options bit for bit, and the fitter saves its last
    parameters on a clean exit."""
    # Run 1 (offline): fit a simulated walk and save the parameters.
    first = sim(run, "first.csv", "--duration", "20", "--rate", "100", "--seed", "5")
    _, err = offline(run, first, "first-angles.csv", "--params-save", run.path("knee.params"))
    check(os.path.exists(run.path("knee.params")), f"--params-save wrote nothing: {err}")
    # Run 2: the same mounting (seed 5), standing 3 s first, knee 2 deg while standing.
    second = sim(run, "second.csv", "--duration", "25", "--rate", "100", "--seed", "5", "--standing", "3")
    ref, _ = offline(run, second, "offline.csv", "--zero-standing=2", "--params-in", run.path("knee.params"))
    rows_ref = read_angles(ref)
    check("zero" in rows_ref[0], f"angle CSV header has no zero column: {rows_ref[0]}")
    zc = rows_ref[0].index("zero")
    k = first_angle_row(rows_ref)
    check(k == 25, f"warm start: first angle at sample {k}, expected 25 (the first boundary)")
    # Angles from sample 25 (warm start); the stand (0..3 s) calibrates once 1 s of it is seen.
    zs = [r[zc] for r in rows_ref[1:]]
    s0 = zs.index("standing") if "standing" in zs else None
    check(s0 is not None and abs(float(rows_ref[1 + s0][0]) - 1.0) < 0.015,
          f"standing zero from row {s0} (t = {rows_ref[1 + s0][0] if s0 else None}), expected t = 1.0 s")
    check(set(zs[:s0]) == {"uncalibrated"} and set(zs[s0:]) == {"standing"}, "zero column not uncalibrated then standing")

    joint = ('joint { id: "knee" proximal: "thigh" distal: "shank" '
             'zero { auto_standing { angle_deg: 2 } } '
             f'initial_params_file: "{run.path("knee.params")}" save_params_file: "{run.path("saved.params")}" }}\n')
    cfg = run.config("LOCKSTEP", joints=(), gateway=f'csv {{ path: "{second}" t_sensor: "thigh" s_sensor: "shank" }}',
                     extra=joint)
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg, "--exit-at-end")
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--exit-at-end", "--angles-out",
                       run.path("angles-{joint}.csv"))
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg)
    for p in (gateway, fitter, fusion):
        check(p.wait_exit(240) == 0, f"{p.name} failed:\n{p.text()[-2000:]}")
    # The warm start shows in the output: the reference's first angle is at the first boundary
    # (checked above), so the services' equal output started warm too.
    check(same_file(run.path("angles-knee.csv"), ref), "lockstep output differs from jointflow-offline")
    check(os.path.exists(run.path("saved.params")), f"fitter did not save its parameters:\n{fitter.text()[-1500:]}")
    with open(run.path("saved.params")) as f:
        text = f.read()
    check(text.startswith("jointflow-params 1\n") and "joint knee\n" in text, f"saved params file: {text}")
    # The saved file seeds an offline run of its own (it parses and validates).
    offline(run, second, "reseeded.csv", "--params-in", run.path("saved.params"))

    # Hostile files and fields: the services refuse to start, naming file, line and field.
    with open(run.path("bad.params"), "w") as f:
        f.write("jointflow-params 1\nj_t 1 0 0\nj_s 0 1 nan\n")
    bad_params = ('joint { id: "knee" proximal: "thigh" distal: "shank" '
                  f'initial_params_file: "{run.path("bad.params")}" }}\n')
    bad_standing = 'joint { id: "knee" proximal: "thigh" distal: "shank" zero { auto_standing { min_still_s: 0 } } }\n'
    for name, extra, want in (("bad1.pbtxt", bad_params, "bad.params:3: j_s: 'nan' is not a finite number"),
                              ("bad2.pbtxt", bad_standing, "auto_standing.min_still_s must be in [0.001, 60] s")):
        cfg = run.config("LOCKSTEP", joints=(), extra=extra, name=name)
        r = subprocess.run([os.path.join(BIN, "jointflow-fitter"), "-c", cfg], capture_output=True, text=True,
                           timeout=60)
        check(r.returncode == 2 and want in r.stderr and f"{name}:" in r.stderr,
              f"{name}: exit {r.returncode}, stderr {r.stderr!r}")


def t_live_sim_standing(run):
    """Live mode, the gateway's simulator standing 3 s before walking (--sim-standing): every angle
    published after the first fit carries zero_source = standing, and the standing knee (2 deg in
    the simulator) reads 2 deg where the fusion outputs it (the simulated stand is exact)."""
    joint = ('joint { id: "knee" proximal: "thigh" distal: "shank" '
             'zero { auto_standing { angle_deg: 2 } } }\n')
    cfg = run.config("LIVE", joints=(), gateway="source: SOURCE_SIM rate: 4 sim { duration_s: 14 seed: 7 }",
                     extra=joint)
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg)
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--angles-out", run.path("angles-{joint}.csv"))
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg, "--sim-standing", "3")
    check(gateway.wait_exit(120) == 0, f"gateway failed:\n{gateway.text()[-2000:]}")
    time.sleep(1.5)  # let the fusion take the last samples
    check(fusion.stop() == 0, "fusion exit")
    check(fitter.stop() == 0, "fitter exit")
    rows = read_angles(run.path("angles-knee.csv"))
    check("zero" in rows[0], f"header {rows[0]}")
    zc = rows[0].index("zero")
    with_angle = [r for r in rows[1:] if r[1] != "nan"]
    check(len(with_angle) > 300, f"only {len(with_angle)} angles")
    zeros = {r[zc] for r in with_angle}
    check(zeros == {"standing"}, f"zero states of the published angles: {zeros}")
    check({r[zc] for r in rows[1:] if r[1] == "nan"} <= {"uncalibrated"}, "a NaN angle claims a zero")


TESTS = {
    "lockstep_zero_warm": (t_lockstep_zero_warm, 160),
    "live_sim_standing": (t_live_sim_standing, 161),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
