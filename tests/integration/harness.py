"""Process harness for the multi-process integration tests: starts the real executables on
loopback (deploy/jointflow-qos.xml, participant profile jointflow_localhost: data over SHM,
discovery over UDP on 127.0.0.1; or jointflow_localhost_udp: all over UDP on 127.0.0.1, see
TRANSPORT), each test on its own DDS domain, with timeouts on everything, and checks that
no Fast DDS shared-memory segment is left behind."""
import csv
import glob
import os
import shutil
import re
import signal
import subprocess
import sys
import tempfile
import time

BIN = os.environ.get("JF_BIN_DIR", "")
SRC = os.environ.get("JF_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
DATA = os.path.join(SRC, "data")
QOS = os.path.join(SRC, "deploy", "jointflow-qos.xml")

# Every integration test runs once per transport (issue 12): JF_IT_TRANSPORT=udp (participant
# profile jointflow_localhost_udp: discovery and data over UDP on 127.0.0.1) or shm (the profile
# jointflow_localhost: discovery over UDP on 127.0.0.1, data over shared memory). Unset = shm, the
# profile as deployed. CMake registers integration.X (udp) and integration.X.shm.
TRANSPORT = os.environ.get("JF_IT_TRANSPORT", "shm")
PROFILES = {"udp": "jointflow_localhost_udp", "shm": "jointflow_localhost"}

# The domains the tests own (one per test, chosen by the test) and, in the same order, free domains
# for their shm variants, so that both variants of every test may run at the same time (e.g. two
# ctest runs, or ctest -j without RUN_SERIAL). Domain ids go up to 232 (port 7400 + 250 d < 65536);
# domain 0 (the deployed configs' default) is left alone. A test on a domain outside USED fails
# with a message: add its range to both lists.
_USED_DOMAINS = [*range(41, 53), *range(100, 102), *range(120, 136), *range(160, 171), *range(180, 230)]
_SHM_DOMAINS = [*range(1, 41), *range(53, 100), *range(102, 120), *range(136, 160), *range(171, 180)]
assert len(_SHM_DOMAINS) >= len(_USED_DOMAINS) and not set(_SHM_DOMAINS) & set(_USED_DOMAINS)


def transport_domain(domain, transport=None):
    """The DDS domain a test that owns `domain` uses under `transport` (default: JF_IT_TRANSPORT)."""
    transport = transport or TRANSPORT
    if transport == "udp":
        return domain
    if domain not in _USED_DOMAINS:
        raise TestFailure(f"domain {domain} has no shm twin: add its range to harness._USED_DOMAINS")
    return _SHM_DOMAINS[_USED_DOMAINS.index(domain)]


class TestFailure(Exception):
    pass


class TestSkipped(Exception):
    """The machine cannot run this test (for example, no permission to create network namespaces)."""


def check(cond, msg):
    if not cond:
        raise TestFailure(msg)


def shm_segments(domain=None):
    """Fast DDS port segments (fastrtps_port<P>) of one domain: P in [7400 + 250 d, 7400 + 250 (d + 1)).
    Other engineers' processes share /dev/shm, so only our domain's ports are attributable to us."""
    out = set()
    for f in glob.glob("/dev/shm/fastrtps_port*") + glob.glob("/dev/shm/sem.fastrtps_port*"):
        m = re.search(r"fastrtps_port(\d+)", f)
        if m and (domain is None or 7400 + 250 * domain <= int(m.group(1)) < 7400 + 250 * (domain + 1)):
            out.add(f)
    return out


def kill_started_with(cfg):
    """SIGKILL, by pid, the processes this test started with this (unique, temporary) config."""
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/cmdline", "rb") as f:
                    args = f.read().split(b"\0")
            except OSError:
                continue
            if cfg.encode() in args:
                try:
                    os.kill(int(d), signal.SIGKILL)
                except OSError:
                    pass


class Proc:
    """One executable with its log file; stopped by SIGINT (clean) or SIGKILL."""

    def __init__(self, work, name, args, prefix=()):
        self.name = name
        self.log_path = os.path.join(work, name + ".log")
        self.log = open(self.log_path, "w")
        # prefix: e.g. ("ip", "netns", "exec", NS), which execs the program (same pid: signals reach it)
        self.p = subprocess.Popen(list(prefix) + [os.path.join(BIN, args[0])] + args[1:], stdout=self.log,
                                  stderr=subprocess.STDOUT, cwd=work)

    def text(self):
        self.log.flush()
        with open(self.log_path) as f:
            return f.read()

    def wait_log(self, pattern, timeout=30.0):
        """Waits for a regex in the log; returns the match."""
        end = time.time() + timeout
        rx = re.compile(pattern)
        while time.time() < end:
            m = rx.search(self.text())
            if m:
                return m
            if self.p.poll() is not None:
                m = rx.search(self.text())
                if m:
                    return m
                raise TestFailure(f"{self.name} exited ({self.p.returncode}) before logging /{pattern}/:\n{self.text()[-3000:]}")
            time.sleep(0.05)
        raise TestFailure(f"{self.name}: no /{pattern}/ within {timeout} s:\n{self.text()[-3000:]}")

    def wait_exit(self, timeout=60.0):
        try:
            return self.p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            stacks = thread_stacks(self.p.pid)  # what it hangs in, before the kill loses it
            self.p.kill()
            self.p.wait()
            raise TestFailure(f"{self.name} did not exit within {timeout} s:\n{self.text()[-3000:]}{stacks}")

    def summary(self, tag, timeout=30.0, **where):
        """Waits for a `[tag] key=value ...` line (summary_lines) whose fields include `where`
        (e.g. joint="knee"); returns its fields. The counts a program prints in this form are read
        as numbers here rather than by matching the sentence around them."""
        end = time.time() + timeout
        while True:
            exited = self.p.poll() is not None
            for fields in summary_lines(self.text(), tag):
                if all(fields.get(k) == v for k, v in where.items()):
                    return fields
            if exited or time.time() > end:
                why = f"exited ({self.p.returncode})" if exited else f"within {timeout} s"
                raise TestFailure(f"{self.name}: no [{tag}] line with {where} ({why}):\n{self.text()[-3000:]}")
            time.sleep(0.05)

    def stop(self, timeout=15.0):
        if self.p.poll() is None:
            self.p.send_signal(signal.SIGINT)
        return self.wait_exit(timeout)

    def kill(self):
        if self.p.poll() is None:
            self.p.kill()
            self.p.wait()


def thread_stacks(pid):
    """Every thread's stack of a hung process, by gdb (optional, scripts/setup.sh): a hang that shows
    once in CI is then diagnosable from its log. Empty when gdb is absent or cannot attach."""
    gdb = shutil.which("gdb")
    if not gdb:
        return "\n(no gdb: thread stacks not printed)"
    try:
        r = subprocess.run([gdb, "-p", str(pid), "-batch", "-nx", "-ex", "set pagination off",
                            "-ex", "thread apply all bt 30"], capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired) as e:
        return f"\n(gdb failed: {e})"
    frames = [ln for ln in r.stdout.splitlines() if ln.startswith(("Thread ", "#"))]
    if not frames:  # say why (e.g. ptrace not permitted, the process gone meanwhile)
        return "\nthread stacks (gdb): none; gdb said:\n" + (r.stdout + r.stderr)[-2000:]
    return "\nthread stacks (gdb):\n" + "\n".join(frames)[-12000:]


class Run:
    """A test's temp dir, processes and cleanup."""

    def __init__(self, name, domain):
        self.name = name
        self.domain = domain
        self.work = tempfile.mkdtemp(prefix=f"jf-{name}-")
        self.procs = []
        self.shm_before = shm_segments(domain)
        self.killed = False

    def start(self, name, *args, prefix=()):
        p = Proc(self.work, name, list(args), prefix)
        self.procs.append(p)
        return p

    def path(self, f):
        return os.path.join(self.work, f)

    def config(self, mode="LOCKSTEP", sensors=("thigh", "shank"), joints=(("knee", "thigh", "shank"),),
               gateway="", extra="", dds_extra="", qos=QOS, profile=None, name="jointflow.pbtxt"):
        profile = profile or PROFILES[TRANSPORT]
        text = "".join(f'sensor {{ id: "{s}" }}\n' for s in sensors)
        text += "".join(f'joint {{ id: "{j}" proximal: "{p}" distal: "{d}" }}\n' for j, p, d in joints)
        text += (f'dds {{ domain_id: {self.domain} profiles_file: "{qos}" '
                 f'participant_profile: "{profile}" {dds_extra} }}\n')
        text += f"mode: {mode}\n"
        text += f"gateway {{ {gateway} }}\n" + extra
        path = self.path(name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def finish(self, ok):
        for p in self.procs:
            if p.p.poll() is None:
                p.stop()
        if self.killed:  # SIGKILL leaves segments by design; remove them as an operator would
            subprocess.run(["fastdds", "shm", "clean"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=30)
        if not self.killed:
            time.sleep(0.2)
            left = shm_segments(self.domain) - self.shm_before
            check(not left, f"shared-memory segments left behind: {sorted(left)}")
        if not ok:
            for p in self.procs:
                print(f"----- {p.name} log -----\n{p.text()[-4000:]}")


_TEXT_FIELDS = {"session", "sensor", "joint"}  # ids: strings even when all digits (a hex session id)


def summary_lines(text, tag):
    """Every `[tag] key=value key=value ...` line of a log, in order, as a dict per line (integer
    values as int). The programs print their counts so (the gateway's [udp-stats] and
    [replay-stats], the fitter's and the fusion's [end-of-stream], the fusion's [commands], ...;
    docs/ARCHITECTURE.md, "Summary lines"). A line's fields end at the first token that is not
    key=value."""
    out = []
    for m in re.finditer(r"\[" + re.escape(tag) + r"\]((?: [A-Za-z_]+=[^\s=]+)+)", text):
        fields = {}
        for kv in m.group(1).split():
            k, v = kv.split("=", 1)
            fields[k] = v if k in _TEXT_FIELDS or not re.fullmatch(r"-?(0|[1-9][0-9]*)", v) else int(v)
        out.append(fields)
    return out


def received_sessions(fusion, joint):
    """The fitter sessions a fusion took parameters from, in the order it first heard them (its
    [received] lines, logged once per new session)."""
    out = []
    for fields in summary_lines(fusion.text(), "received"):
        if fields.get("joint") == joint and (not out or out[-1] != fields["session"]):
            out.append(fields["session"])
    return out


def read_angles(path, status_rows=False):
    """The angle CSV's rows (header first). A live fusion also writes status rows while a sensor
    sends nothing (status sensor_lost:<ids>, angles NaN): they are not angles, so they are left
    out unless status_rows."""
    with open(path) as f:
        rows = list(csv.reader(f))
    if status_rows:
        return rows
    return [r for r in rows if not (len(r) > 5 and r[5].startswith("sensor_lost"))]


def offline(run, csv_in, out_name):
    out = run.path(out_name)
    r = subprocess.run([os.path.join(BIN, "jointflow-offline"), csv_in, "-o", out, "-q"], timeout=300,
                       capture_output=True, text=True)
    check(r.returncode == 0, f"jointflow-offline failed: {r.stderr}")
    return out


def sim(run, name, *args):
    """jointflow-sim ARGS writing the run's file `name`; returns its path."""
    out = run.path(name)
    r = subprocess.run([os.path.join(BIN, "jointflow-sim"), "--out", out, *args], capture_output=True, text=True,
                       timeout=120)
    check(r.returncode == 0, f"jointflow-sim failed: {r.stderr}")
    return out


def same_file(a, b):
    with open(a, "rb") as fa, open(b, "rb") as fb:
        da, db = fa.read(), fb.read()
    if da == db:
        return True
    la, lb = da.decode().splitlines(), db.decode().splitlines()
    for i, (x, y) in enumerate(zip(la, lb)):
        if x != y:
            print(f"first difference at line {i + 1}:\n  services: {x}\n  offline:  {y}")
            break
    print(f"lines: {len(la)} vs {len(lb)}")
    return False


def versions_change_only_at_boundaries(rows, check_every=25):
    """Row i (0-based data row) may carry a new params_version only if i % check_every == 0, i.e.
    right after the boundary that ended at sample i-1."""
    prev = None
    for i, r in enumerate(rows[1:]):
        v = r[4]
        if prev is not None and v != prev and i % check_every != 0:
            return f"params_version changed {prev}->{v} at sample {i}, not after a boundary"
        prev = v
    return None


def main(tests):
    name = sys.argv[1] if len(sys.argv) > 1 else ""
    if name not in tests:
        print(f"usage: {os.path.basename(sys.argv[0])} TEST  (" + ", ".join(tests) + ")")
        return 2
    if TRANSPORT not in PROFILES:
        print(f"JF_IT_TRANSPORT={TRANSPORT!r}: must be one of {sorted(PROFILES)}")
        return 2
    fn, domain = tests[name]
    run = Run(name, transport_domain(domain))
    print(f"{name}: transport {TRANSPORT} (participant profile {PROFILES[TRANSPORT]}), DDS domain {run.domain}")
    ok = False
    t0 = time.time()
    try:
        fn(run)
        ok = True
    except TestSkipped as e:
        print(f"SKIP {name}: {e}")
        shutil.rmtree(run.work, ignore_errors=True)
        return 77
    except TestFailure as e:
        print(f"FAIL {name}: {e}")
    finally:
        if not ok:
            for p in run.procs:
                p.kill()
            run.killed = True
        try:
            run.finish(ok)
        except TestFailure as e:
            print(f"FAIL {name}: {e}")
            ok = False
    if ok:
        shutil.rmtree(run.work, ignore_errors=True)
    else:
        print(f"logs and outputs kept in {run.work}")
    print(f"{'PASS' if ok else 'FAIL'} {name} ({time.time() - t0:.1f} s)")
    return 0 if ok else 1
