"""Shared by the lockstep integration tests (not a test file): a lockstep gateway -> fitter ->
fusion run on CSV sources, and the check that a joint's output is complete and equals
jointflow-offline bit for bit, read from structured outputs only (the angle CSVs and the
programs' [end-of-stream] key=value lines)."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import DATA, check, offline, read_angles, same_file, versions_change_only_at_boundaries  # noqa: E402

REC = os.path.join(DATA, "openaxes_circle-100.csv")


def lockstep_pipeline(run, csv_sources, joints, sensors, gateway_extra=""):
    """Starts fitter + fusion (lockstep, --exit-at-end) and the gateway; returns the processes."""
    gw = " ".join(f'csv {{ path: "{p}" t_sensor: "{t}" s_sensor: "{s}" }}' for p, t, s in csv_sources)
    gw += " " + gateway_extra
    cfg = run.config("LOCKSTEP", sensors=sensors, joints=joints, gateway=gw)
    fitter = run.start("fitter", "jointflow-fitter", "-c", cfg, "--exit-at-end")
    fusion = run.start("fusion", "jointflow-fusion", "-c", cfg, "--exit-at-end",
                       "--angles-out", run.path("angles-{joint}.csv"))
    fitter.wait_log("ready")
    fusion.wait_log("ready")
    gateway = run.start("gateway", "jointflow-gateway", "-c", cfg)
    for p in (gateway, fitter, fusion):
        check(p.wait_exit(240) == 0, f"{p.name} failed:\n{p.text()[-2000:]}")
    return gateway, fitter, fusion


def grid_samples(csv_in):
    """The fitter's default check grid for this file: 0.25 s at the rate of its first 8 time
    stamps (25 samples at 100 Hz, 31 at 125 Hz; both divide the default window there)."""
    with open(csv_in) as f:
        hdr = f.readline().strip().split(",")
        ti = hdr.index("t")
        t = [float(f.readline().split(",")[ti]) for _ in range(8)]
    dt = sorted(b - a for a, b in zip(t, t[1:]))[3]
    return max(8, round(0.25 / dt))


def check_lockstep_joint(run, fitter, fusion, joint, csv_in, check_every=None):
    check_every = check_every or grid_samples(csv_in)
    rows = read_angles(run.path(f"angles-{joint}.csv"))
    n = len(rows) - 1
    ref = offline(run, csv_in, f"offline-{joint}.csv")
    check(len(read_angles(ref)) - 1 == n, f"{joint}: {n} angles, offline has {len(read_angles(ref)) - 1}")
    # Every sample delivered and an angle published for it.
    fu = fusion.summary("end-of-stream", joint=joint)
    check((fu["angles"], fu["unpaired"], fu["invalid"], fu["missing"]) == (n, 0, 0, 0),
          f"{joint}: fusion did not publish one angle per row ({n} rows): {fu}")
    # Every boundary (each window and each check between) has its parameters published.
    fi = fitter.summary("end-of-stream", joint=joint)
    check((fi["samples"], fi["boundaries"], fi["unpaired"], fi["missing"]) == (n, n // check_every, 0, 0),
          f"{joint}: expected {n} samples and {n // check_every} boundaries, fitter says {fi}")
    err = versions_change_only_at_boundaries(rows, check_every)
    check(err is None, f"{joint}: {err}")
    check(same_file(run.path(f"angles-{joint}.csv"), ref), f"{joint}: lockstep output differs from jointflow-offline")
    versions = {r[4] for r in rows[1:]}
    check(len(versions) > 2, f"{joint}: parameters never changed ({versions})")
