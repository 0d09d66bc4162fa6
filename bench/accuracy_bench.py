#!/usr/bin/env python3
"""Accuracy benchmark of issue 13 (targets, not timed tests): simulates knees with jointflow-sim,
runs jointflow-offline with its defaults (plus any --offline-args) and reports, per case and seed:

  rates   RMSE (deg, one offset removed, first 8 s excluded) and slip refits, gait at 40-1000 Hz
  start   time of the first angle after motion starts (s), and the RMS / max error of the first
          4 s after the first fit against the offset of the rest of the run (deg)
  sigma   the angle's 1-sigma (sigma_deg): share of samples with |error| <= sigma and <= 2 sigma
          (error = angle - truth - one offset, t >= 8 s), gait at 100 Hz, 90 s, rigid and 1 deg
          wobble, per seed and pooled, and pooled over 8-20 s and from 20 s
  slip    zero shift after a slip (deg: mean error from 10 s after the slip to the end minus the
          mean error over the 10 s before it), the recovery time (s: from the slip until the
          trailing 1-s RMS error against the pre-slip offset stays below 2 deg), the RMSE from 10 s
          after the slip and the RMSE before it (8 s to the slip), each with its own offset removed,
          and the slip effect (deg: the zero shift of the difference between this run's error and
          the error of the same simulation without the slip; under wobble the zero wanders by
          itself, and this is what the slip did)

--motion exo simulates every case with jointflow-sim's exoskeleton gait preset (70 steps/min,
0.45 m/s, no turns: core/src/sim/motion_preset.cpp) instead of the default walk.

The metrics are computed here from the simulator's truth (ref_deg), independently of the estimator.
Usage: bench/accuracy_bench.py [--bin build/bin] [--cases rates,start,slip,sigma] [--seeds 21,22,23]
                               [--motion walk|exo] [--offline-args "--window 500"] [--tmp DIR]
Runs under `nice`; keep the seed list short on a shared machine.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile


def run(cmd):
    r = subprocess.run(["nice"] + cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("failed: " + " ".join(cmd) + "\n" + r.stderr)
    return r


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def estimate(args, sim_args, tag, with_sigma=False):
    """Simulates, runs the offline pipeline; returns (t, est_deg, ref_deg, slip_refits[, sigma_deg])."""
    d = args.tmp
    inp = os.path.join(d, tag + ".csv")
    out = os.path.join(d, tag + "_angles.csv")
    par = os.path.join(d, tag + "_params.csv")
    motion = [] if args.motion == "walk" else ["--motion", args.motion]  # walk: the former command
    run([os.path.join(args.bin, "jointflow-sim"), "--out", inp] + motion + sim_args)
    run([os.path.join(args.bin, "jointflow-offline"), inp, "-o", out, "--params-out", par, "-q"]
        + args.offline_args.split())
    ref = read_csv(inp)
    est = read_csv(out)
    t = [num(r["t"]) for r in ref]
    e = [num(r["angle_deg"]) for r in est]
    g = [num(r["ref_deg"]) for r in ref]
    refits = 0
    last_version = None
    for r in read_csv(par):
        if r.get("status") == "slip_refit" and r.get("version") != last_version:
            refits += 1
        last_version = r.get("version")
    if with_sigma:
        return t, e, g, refits, [num(r["sigma_deg"]) for r in est]
    return t, e, g, refits


def case_sigma(args):
    print("sigma: gait 100 Hz 90 s; % of samples (t >= 8 s) with |error| <= sigma / <= 2 sigma")
    for wobble in (0.0, 1.0):
        cells, n, n1, n2 = [], 0, 0, 0
        part = [[0, 0, 0], [0, 0, 0]]  # samples, within 1 sigma, within 2 sigma: 8-20 s, from 20 s
        for seed in args.seeds:
            sim = ["--rate", "100", "--duration", "90", "--seed", str(seed), "--gyr-noise", "0.01",
                   "--acc-noise", "0.05"] + (["--wobble", str(wobble)] if wobble > 0 else [])
            t, e, g, _, sg = estimate(args, sim, "sigma%g_%d" % (wobble, seed), with_sigma=True)
            idx = [i for i in range(len(t)) if t[i] >= 8.0 and math.isfinite(e[i])]
            m = mean([e[i] - g[i] for i in idx])
            a1 = sum(1 for i in idx if abs(e[i] - g[i] - m) <= sg[i])
            a2 = sum(1 for i in idx if abs(e[i] - g[i] - m) <= 2.0 * sg[i])
            cells.append("%.1f/%.1f" % (100.0 * a1 / len(idx), 100.0 * a2 / len(idx)))
            n, n1, n2 = n + len(idx), n1 + a1, n2 + a2
            # Where the misses are: the first seconds (8-20 s, a young Allan variance) and the rest.
            for k, sel in enumerate(([i for i in idx if t[i] < 20.0], [i for i in idx if t[i] >= 20.0])):
                part[k][0] += len(sel)
                part[k][1] += sum(1 for i in sel if abs(e[i] - g[i] - m) <= sg[i])
                part[k][2] += sum(1 for i in sel if abs(e[i] - g[i] - m) <= 2.0 * sg[i])
        print("  wobble %g deg: %s  pooled %.1f/%.1f" % (wobble, "  ".join(cells), 100.0 * n1 / n, 100.0 * n2 / n))
        print("    pooled 8-20 s %s, from 20 s %s" % tuple(
            "%.1f/%.1f" % (100.0 * p[1] / p[0], 100.0 * p[2] / p[0]) if p[0] else "-" for p in part))


def mean(xs):
    return sum(xs) / len(xs) if xs else math.nan


def rms(xs):
    return math.sqrt(sum(x * x for x in xs) / len(xs)) if xs else math.nan


def errors(t, e, g, t0, t1):
    return [e[i] - g[i] for i in range(len(t)) if t0 <= t[i] < t1 and math.isfinite(e[i])]


def case_rates(args):
    print("rates: gait, defaults, RMSE (deg, offset removed, t >= 8 s) / slip refits")
    for rate in (40, 100, 200, 1000):
        cells = []
        for seed in args.seeds:
            dur = 40 if rate >= 1000 else 60
            t, e, g, refits = estimate(args, ["--rate", str(rate), "--duration", str(dur), "--seed", str(seed),
                                              "--gyr-noise", "0.01", "--acc-noise", "0.05"] + args.wobble,
                                       "rate%d_%d" % (rate, seed))
            err = errors(t, e, g, 8.0, 1e9)
            m = mean(err)
            cells.append("%.2f/%d" % (rms([x - m for x in err]), refits))
        print("  %5d Hz: %s" % (rate, "  ".join(cells)))


def case_start(args):
    print("start: 6 s standing, then gait; first angle after motion starts (s); first 4 s after "
          "the first fit RMS / max (deg) against the offset of the rest")
    for rate in (40, 100, 1000):
        cells = []
        for seed in args.seeds:
            standing = 6.0
            t, e, g, _ = estimate(args, ["--rate", str(rate), "--duration", "40", "--seed", str(seed),
                                         "--standing", str(standing), "--gyr-noise", "0.01",
                                         "--acc-noise", "0.05"] + args.wobble, "start%d_%d" % (rate, seed))
            first = next((t[i] for i in range(len(t)) if math.isfinite(e[i])), math.nan)
            m = mean(errors(t, e, g, first + 4.0, 1e9))
            tr = [x - m for x in errors(t, e, g, first, first + 4.0)]
            cells.append("%.2fs %.2f/%.2f" % (first - standing, rms(tr), max(abs(x) for x in tr) if tr else math.nan))
        print("  %5d Hz: %s" % (rate, "  ".join(cells)))


SLIPS = [
    # name, rate, sim args (slip at 30 s)
    ("thigh +50 (100 Hz)", 100, ["--slip", "T:30:50"]),
    ("thigh -50 (100 Hz)", 100, ["--slip", "T:30:-50"]),
    ("thigh 50, 1 deg wobble (200 Hz)", 200, ["--slip", "T:30:50", "--wobble", "1"]),
    ("thigh -50, 1 deg wobble (200 Hz)", 200, ["--slip", "T:30:-50", "--wobble", "1"]),
    ("shank -35, 1 deg wobble (200 Hz)", 200, ["--slip", "S:30:-35", "--wobble", "1"]),
    ("shank -35 (100 Hz)", 100, ["--slip", "S:30:-35"]),
    ("shank -35 plus 2 cm shift (100 Hz)", 100, ["--slip", "S:30:-35:0.2:0.02"]),
]


def case_slip(args):
    print("slip at 30 s (%s): zero shift (deg) / recovery to < 2 deg 1-s RMS (s) / RMSE 10 s after (deg) "
          "/ RMSE 8 s to the slip (deg) / slip effect (deg: the zero shift against the same run without "
          "the slip)" % args.motion)
    for name, rate, extra in SLIPS:
        cells = []
        for seed in args.seeds:
            t, e, g, _ = estimate(args, ["--rate", str(rate), "--duration", "55", "--seed", str(seed),
                                         "--gyr-noise", "0.01", "--acc-noise", "0.05"] + extra,
                                  "slip%d_%d_%s" % (rate, seed, extra[1].replace(":", "_")))
            ts = 30.0
            pre = mean(errors(t, e, g, ts - 10.0, ts))
            post_err = errors(t, e, g, ts + 10.0, 1e9)
            post = mean(post_err)
            before = errors(t, e, g, 8.0, ts)
            # Trailing 1-s RMS against the pre-slip offset; recovery = last time it is >= 2 deg.
            idx = [i for i in range(len(t)) if t[i] >= ts and math.isfinite(e[i])]
            last_bad = ts
            win = []
            for i in idx:
                win.append((t[i], (e[i] - g[i] - pre) ** 2))
                while win and win[0][0] <= t[i] - 1.0:
                    win.pop(0)
                if t[i] >= ts + 1.0 and math.sqrt(sum(w for _, w in win) / len(win)) >= 2.0:
                    last_bad = t[i]
            # The same run without the slip (same seed: identical data before it). Under wobble the
            # zero wanders by itself (1-2 deg over tens of seconds); the difference of the two
            # runs' errors is what the slip did.
            base = [a for a in extra if a != "--slip" and a != extra[extra.index("--slip") + 1]]
            t0, e0, g0, _ = estimate(args, ["--rate", str(rate), "--duration", "55", "--seed", str(seed),
                                            "--gyr-noise", "0.01", "--acc-noise", "0.05"] + base,
                                     "noslip%d_%d_%s" % (rate, seed, "_".join(base) or "rigid"))
            diff = [e[i] - e0[i] for i in range(min(len(e), len(e0)))]
            effect = (mean([diff[i] for i in range(len(diff)) if t[i] >= ts + 10.0 and math.isfinite(diff[i])])
                      - mean([diff[i] for i in range(len(diff)) if ts - 10.0 <= t[i] < ts and math.isfinite(diff[i])]))
            cells.append("%+.2f/%.2fs/%.2f/%.2f/%+.2f" % (post - pre, last_bad - ts, rms([x - post for x in post_err]),
                                                       rms([x - mean(before) for x in before]), effect))
        print("  %-34s %s" % (name, "  ".join(cells)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default="build/bin")
    ap.add_argument("--cases", default="rates,start,slip")
    ap.add_argument("--seeds", default="21,22,23")
    ap.add_argument("--wobble", default="0", help="deg RMS soft-tissue wobble for the rates/start cases")
    ap.add_argument("--motion", default="walk", choices=["walk", "exo"],
                    help="jointflow-sim gait preset for every case (default walk)")
    ap.add_argument("--offline-args", default="")
    ap.add_argument("--tmp", default="")
    args = ap.parse_args()
    args.seeds = [int(s) for s in args.seeds.split(",")]
    args.wobble = ["--wobble", args.wobble] if float(args.wobble) > 0 else []
    tmp = None
    if not args.tmp:
        tmp = tempfile.TemporaryDirectory()
        args.tmp = tmp.name
    for c in args.cases.split(","):
        {"rates": case_rates, "start": case_start, "slip": case_slip, "sigma": case_sigma}[c](args)


if __name__ == "__main__":
    main()
