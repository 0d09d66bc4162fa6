"""Two "compute nodes" on one machine for the multi-node integration test: two network namespaces
joined by a veth pair, each with its own address, so that the services on them share nothing but
that link (no loopback, no shared-memory transport: the node profile is UDP only). Traffic never
leaves the namespaces the test creates. Needs root (CAP_NET_ADMIN) and iproute2; without them the
test is skipped, not failed."""
import os
import re
import shutil
import subprocess
import time

from harness import QOS, TestFailure, TestSkipped


def _ip(*args, check=True):
    r = subprocess.run(["ip", *args], capture_output=True, text=True, timeout=20)
    if check and r.returncode != 0:
        raise TestFailure(f"ip {' '.join(args)}: {r.stderr.strip()}")
    return r


class NetNodes:
    def __init__(self, tag):
        pid = os.getpid() % 100000
        self.ns = [f"jf{tag}a{pid}", f"jf{tag}b{pid}"]
        self.dev = [f"jfva{pid}", f"jfvb{pid}"]  # interface names: at most 15 characters
        self.addr = ["10.231.7.1", "10.231.7.2"]
        self.created = []

    def up(self):
        if shutil.which("ip") is None:
            raise TestSkipped("iproute2 ('ip') is not installed")
        r = _ip("netns", "add", self.ns[0], check=False)
        if r.returncode != 0:
            raise TestSkipped(f"cannot create a network namespace here: {r.stderr.strip()}")
        self.created.append(self.ns[0])
        _ip("netns", "add", self.ns[1])
        self.created.append(self.ns[1])
        r = _ip("link", "add", self.dev[0], "type", "veth", "peer", "name", self.dev[1], check=False)
        if r.returncode != 0:
            self.down()
            raise TestSkipped(f"cannot create a veth pair here: {r.stderr.strip()}")
        for i in (0, 1):
            _ip("link", "set", self.dev[i], "netns", self.ns[i])
            _ip("-n", self.ns[i], "addr", "add", f"{self.addr[i]}/24", "dev", self.dev[i])
            _ip("-n", self.ns[i], "link", "set", self.dev[i], "up")
            _ip("-n", self.ns[i], "link", "set", "lo", "up")

    def down(self):
        for ns in self.created:  # deleting a namespace deletes its end of the veth pair, and the pair
            _ip("netns", "del", ns, check=False)
        self.created = []

    def prefix(self, i):
        return ("ip", "netns", "exec", self.ns[i])

    def rx_bytes(self, i):
        out = _ip("-n", self.ns[i], "-s", "link", "show", "dev", self.dev[i]).stdout
        m = re.search(r"RX:.*\n\s*(\d+)", out)
        return int(m.group(1)) if m else 0

    def profiles(self, path, i):
        """deploy/jointflow-qos.xml plus a participant profile `jointflow_node` for node i: UDPv4 on
        its own address only, unicast discovery with the other node (and itself) as initial peers,
        no multicast. This is the profile a deployment on a LAN without multicast uses."""
        addr, peer = self.addr[i], self.addr[1 - i]
        text = open(QOS).read()
        transport = (f"<transport_descriptor><transport_id>jf_node_udp</transport_id><type>UDPv4</type>"
                     f"<interfaceWhiteList><address>{addr}</address></interfaceWhiteList></transport_descriptor>")
        loc = "<locator><udpv4><address>{}</address></udpv4></locator>"
        participant = (
            '<participant profile_name="jointflow_node"><rtps>'
            "<useBuiltinTransports>false</useBuiltinTransports>"
            "<userTransports><transport_id>jf_node_udp</transport_id></userTransports>"
            "<builtin><discovery_config><leaseDuration><sec>10</sec></leaseDuration></discovery_config>"
            "<avoid_builtin_multicast>true</avoid_builtin_multicast>"
            f"<metatrafficUnicastLocatorList>{loc.format(addr)}</metatrafficUnicastLocatorList>"
            f"<initialPeersList>{loc.format(addr)}{loc.format(peer)}</initialPeersList></builtin>"
            f"<defaultUnicastLocatorList>{loc.format(addr)}</defaultUnicastLocatorList>"
            "</rtps></participant>")
        if "</transport_descriptors>" not in text or "</profiles>" not in text:
            raise TestFailure(f"{QOS}: no <transport_descriptors> or </profiles> to extend")
        text = text.replace("</transport_descriptors>", transport + "</transport_descriptors>", 1)
        text = text.replace("</profiles>", participant + "</profiles>", 1)
        with open(path, "w") as f:
            f.write(text)
        return path


class NetStar:
    """n "compute nodes" on one machine, star-wired: network namespace 0 holds a bridge (the
    switch, with node 0's address on it), every other namespace a veth pair into that bridge. Each
    node has its own address on 10.231.8.0/24; nothing but the bridge joins them. Needs root and
    iproute2 (with bridge support); without them the test is skipped, not failed."""

    def __init__(self, tag, n):
        pid = os.getpid() % 100000
        self.ns = [f"jf{tag}{i}p{pid}" for i in range(n)]
        self.br = "jfbr0"  # inside namespace 0, so no clash with anything outside
        self.dev = [None] + [f"jf{i}n{pid}" for i in range(1, n)]  # node end (<= 15 characters)
        self.peer = [None] + [f"jf{i}s{pid}" for i in range(1, n)]  # bridge end, in namespace 0
        self.addr = [f"10.231.8.{i + 1}" for i in range(n)]
        self.created = []

    def up(self):
        if shutil.which("ip") is None:
            raise TestSkipped("iproute2 ('ip') is not installed")
        r = _ip("netns", "add", self.ns[0], check=False)
        if r.returncode != 0:
            raise TestSkipped(f"cannot create a network namespace here: {r.stderr.strip()}")
        self.created.append(self.ns[0])
        for ns in self.ns[1:]:
            _ip("netns", "add", ns)
            self.created.append(ns)
        r = _ip("-n", self.ns[0], "link", "add", self.br, "type", "bridge", check=False)
        if r.returncode != 0:
            self.down()
            raise TestSkipped(f"cannot create a bridge here: {r.stderr.strip()}")
        _ip("-n", self.ns[0], "addr", "add", f"{self.addr[0]}/24", "dev", self.br)
        _ip("-n", self.ns[0], "link", "set", self.br, "up")
        _ip("-n", self.ns[0], "link", "set", "lo", "up")
        for i in range(1, len(self.ns)):
            r = _ip("link", "add", self.dev[i], "type", "veth", "peer", "name", self.peer[i], check=False)
            if r.returncode != 0:
                self.down()
                raise TestSkipped(f"cannot create a veth pair here: {r.stderr.strip()}")
            _ip("link", "set", self.dev[i], "netns", self.ns[i])
            _ip("link", "set", self.peer[i], "netns", self.ns[0])
            _ip("-n", self.ns[0], "link", "set", self.peer[i], "master", self.br)
            _ip("-n", self.ns[0], "link", "set", self.peer[i], "up")
            _ip("-n", self.ns[i], "addr", "add", f"{self.addr[i]}/24", "dev", self.dev[i])
            _ip("-n", self.ns[i], "link", "set", self.dev[i], "up")
            _ip("-n", self.ns[i], "link", "set", "lo", "up")
        # The kernel reports a veth's carrier (operstate UP) with a delay of up to ~1 s; Fast DDS
        # started before that found no usable interface ("All whitelist interfaces were filtered
        # out") once in a test run. Wait for every link to be up.
        end = time.time() + 10
        pending = [(self.ns[0], self.br)] + [(self.ns[i], self.dev[i]) for i in range(1, len(self.ns))]
        while pending and time.time() < end:
            pending = [(ns, d) for ns, d in pending
                       if "state UP" not in _ip("-n", ns, "link", "show", "dev", d).stdout]
            time.sleep(0.1)
        if pending:
            self.down()
            raise TestFailure(f"links not up within 10 s: {pending}")

    def down(self):
        for ns in self.created:  # deleting a namespace deletes the veth ends and the bridge in it
            _ip("netns", "del", ns, check=False)
        self.created = []

    def prefix(self, i):
        return ("ip", "netns", "exec", self.ns[i])

    def rx_bytes(self, i):
        dev = self.br if i == 0 else self.dev[i]
        out = _ip("-n", self.ns[i], "-s", "link", "show", "dev", dev).stdout
        m = re.search(r"RX:.*\n\s*(\d+)", out)
        return int(m.group(1)) if m else 0

    def profiles(self, path, i):
        """deploy/jointflow-qos.xml plus a participant profile `jointflow_node` for node i: UDPv4 on
        its own address only, no multicast and NO initial peers: it finds the others only through
        a discovery server (dds.discovery_server in the config)."""
        addr = self.addr[i]
        text = open(QOS).read()
        transport = (f"<transport_descriptor><transport_id>jf_node_udp</transport_id><type>UDPv4</type>"
                     f"<interfaceWhiteList><address>{addr}</address></interfaceWhiteList></transport_descriptor>")
        loc = f"<locator><udpv4><address>{addr}</address></udpv4></locator>"
        participant = (
            '<participant profile_name="jointflow_node"><rtps>'
            "<useBuiltinTransports>false</useBuiltinTransports>"
            "<userTransports><transport_id>jf_node_udp</transport_id></userTransports>"
            "<builtin><discovery_config><leaseDuration><sec>10</sec></leaseDuration></discovery_config>"
            "<avoid_builtin_multicast>true</avoid_builtin_multicast>"
            f"<metatrafficUnicastLocatorList>{loc}</metatrafficUnicastLocatorList></builtin>"
            f"<defaultUnicastLocatorList>{loc}</defaultUnicastLocatorList>"
            "</rtps></participant>")
        if "</transport_descriptors>" not in text or "</profiles>" not in text:
            raise TestFailure(f"{QOS}: no <transport_descriptors> or </profiles> to extend")
        text = text.replace("</transport_descriptors>", transport + "</transport_descriptors>", 1)
        text = text.replace("</profiles>", participant + "</profiles>", 1)
        with open(path, "w") as f:
            f.write(text)
        return path
