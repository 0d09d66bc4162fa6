"""Shared by the tests that look at what crosses the wire (not a test file): a loopback capture
that counts RTPS user-data submessages and looks for a byte string in clear (test_security,
test_transport), and a scanner of the Fast DDS shared-memory data segments."""
import glob
import os
import socket
import threading

from harness import TestSkipped


def rtps_user_data(payload):
    """Number of DATA / DATA_FRAG submessages of user (non-builtin) writers in one RTPS message:
    the samples of jointflow's topics, as opposed to discovery, heartbeats, acknacks and gaps.
    RTPS 2.x: 20-byte header ("RTPS", version, vendor, GUID prefix), then submessages of
    id (1 byte), flags (bit 0: little endian), length (2 bytes); DATA (0x15) and DATA_FRAG (0x16)
    carry extraFlags (2), octetsToInlineQos (2), readerId (4), writerId (4), whose last byte is
    the entity kind: builtin entities have kinds 0xC0-0xFF, user writers 0x02 / 0x03."""
    if len(payload) < 20 or payload[:4] != b"RTPS":
        return 0
    n, i = 0, 20
    while i + 4 <= len(payload):
        sid, flags = payload[i], payload[i + 1]
        length = int.from_bytes(payload[i + 2:i + 4], "little" if flags & 1 else "big")
        body = payload[i + 4:i + 4 + length]
        if sid in (0x15, 0x16) and len(body) >= 12 and body[11] & 0xC0 == 0:
            n += 1
        if length == 0:  # "extends to the end of the message"
            break
        i += 4 + length
    return n


class LoopbackSniffer(threading.Thread):
    """Captures the UDP datagrams on the loopback interface to the ports of one DDS domain
    (7400 + 250 d ... +250), counts the user data submessages in them (rtps_user_data) and looks
    for a byte string in them: unencrypted keyed samples carry their key in clear (the joint id of
    every angle, parameter and progress sample; IMU frames carry sensor indices, not ids). Needs root
    (a raw AF_PACKET socket); raises TestSkipped without it."""

    def __init__(self, domain, needle):
        super().__init__(daemon=True)
        self.lo, self.hi = 7400 + 250 * domain, 7400 + 250 * (domain + 1)
        self.needle, self.datagrams, self.hits, self.user_data = needle, 0, 0, 0
        self.done = threading.Event()
        try:
            self.sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))
            self.sock.bind(("lo", 0))
        except (PermissionError, OSError) as e:
            raise TestSkipped(f"cannot capture on loopback here: {e}")
        self.sock.settimeout(0.1)

    def run(self):
        while not self.done.is_set():
            try:
                frame = self.sock.recv(65535)
            except socket.timeout:
                continue
            ip = frame[14:]  # loopback frames carry an Ethernet header
            if len(ip) < 28 or ip[0] >> 4 != 4 or ip[9] != 17:
                continue
            udp = ip[(ip[0] & 15) * 4:]
            dport = int.from_bytes(udp[2:4], "big")
            if self.lo <= dport < self.hi:
                self.datagrams += 1
                self.user_data += rtps_user_data(udp[8:])
                if self.needle in udp[8:]:
                    self.hits += 1

    def stop(self):
        self.done.set()
        self.join()
        self.sock.close()


class ShmScanner(threading.Thread):
    """Reads, ten times a second, the Fast DDS shared-memory data segments (/dev/shm/fastrtps_*, not the
    port rings) that appeared after it was made and looks for a byte string in them: with the shm
    transport the samples sit there in the sender's segment. `segments` = how many were seen."""

    def __init__(self, needle):
        super().__init__(daemon=True)
        self.needle, self.hits, self.seen = needle, 0, set()
        self.before = set(self.data_segments())
        # Fast DDS data-sharing pools (fast_datasharing_*): dds.data_sharing is off by default, so
        # none may appear (Fast DDS 2.9 would otherwise use them for the bounded IMU frames).
        self.datasharing_before, self.datasharing = set(self.datasharing_segments()), set()
        self.done = threading.Event()

    @staticmethod
    def data_segments():
        return [f for f in glob.glob("/dev/shm/fastrtps_*") if not os.path.basename(f).startswith("fastrtps_port")
                and not f.endswith("_el")]

    @staticmethod
    def datasharing_segments():
        return [f for f in glob.glob("/dev/shm/fast_datasharing_*") if not f.endswith("_el")]

    def run(self):
        # At once, then every 0.1 s: a lockstep run on an idle machine lasts ~0.45 s, and the
        # segments go with their processes (a first look after 0.5 s saw none on a CI machine).
        while True:
            for f in set(self.data_segments()) - self.before:
                self.seen.add(f)
                try:
                    with open(f, "rb") as fh:
                        self.hits += fh.read().count(self.needle)
                except OSError:
                    pass  # removed meanwhile
            self.datasharing |= set(self.datasharing_segments()) - self.datasharing_before
            if self.done.wait(0.1):
                return

    def stop(self):
        self.done.set()
        self.join()
