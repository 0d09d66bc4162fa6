#!/usr/bin/env python3
"""Two joints sharing one sensor (knee = thigh+shank, ankle = shank+foot), lockstep: both joints'
angles equal jointflow-offline bit for bit. One test per ctest entry: test_shared_sensor.py <test>.
two_joints_shared_sensor: the knee from one recording, the ankle's foot sensor from a second.
Env: JF_BIN_DIR (built executables), JF_SOURCE_DIR (repo). DDS domain 43."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import DATA, main  # noqa: E402
from lockstep_fixture import REC, check_lockstep_joint, lockstep_pipeline  # noqa: E402


def t_two_joints_shared_sensor(run):
    # knee = (thigh, shank) from one recording; ankle = (shank, foot): its T columns are the knee's
    # S columns (the same shank sensor), its S columns come from a second recording.
    a = open(REC).read().splitlines()
    b = open(os.path.join(DATA, "openaxes_circle-150.csv")).read().splitlines()
    n = min(len(a), len(b))
    hdr = a[0].split(",")
    ti = [hdr.index(c) for c in ("gyr_t_x", "gyr_t_y", "gyr_t_z", "acc_t_x", "acc_t_y", "acc_t_z")]
    si = [hdr.index(c) for c in ("gyr_s_x", "gyr_s_y", "gyr_s_z", "acc_s_x", "acc_s_y", "acc_s_z")]
    hb = b[0].split(",")
    sbi = [hb.index(hdr[i]) for i in si]
    knee, ankle = [a[0]], [a[0]]
    for k in range(1, n):
        ra, rb = a[k].split(","), b[k].split(",")
        knee.append(a[k])
        row = list(ra)
        for dst, src in zip(ti, si):
            row[dst] = ra[src]
        for dst, src in zip(si, sbi):
            row[dst] = rb[src]
        ankle.append(",".join(row))
    kp, ap = run.path("knee.csv"), run.path("ankle.csv")
    open(kp, "w").write("\n".join(knee) + "\n")
    open(ap, "w").write("\n".join(ankle) + "\n")
    _, fitter, fusion = lockstep_pipeline(
        run, [(kp, "thigh", "shank"), (ap, "", "foot")],
        [("knee", "thigh", "shank"), ("ankle", "shank", "foot")], ("thigh", "shank", "foot"))
    check_lockstep_joint(run, fitter, fusion, "knee", kp)
    check_lockstep_joint(run, fitter, fusion, "ankle", ap)


TESTS = {
    "two_joints_shared_sensor": (t_two_joints_shared_sensor, 43),
}

if __name__ == "__main__":
    sys.exit(main(TESTS))
