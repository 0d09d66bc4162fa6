"""The IMU boards' UDP datagram (idl/imu_packet.proto: ImuPacket of ImuReadings) encoded by hand,
for tests that play a board: a minimal Protobuf wire encoder (only what the gateway reads), and a
free UDP port on loopback for the gateway to bind."""
import math
import socket
import struct


def varint(v):
    v &= (1 << 64) - 1  # int64 negatives as 10-byte two's complement
    out = bytearray()
    while True:
        b = v & 0x7F
        v >>= 7
        if v:
            out.append(b | 0x80)
        else:
            out.append(b)
            return bytes(out)


def f_varint(field, v):
    """A varint field; 0 is left out, as proto3 does."""
    return varint(field << 3) + varint(v) if v else b""


def f_double(field, v):
    """A double field; 0.0 is left out, as proto3 does (NaN is kept)."""
    return varint((field << 3) | 1) + struct.pack("<d", v) if v != 0.0 or math.isnan(v) else b""


def f_bytes(field, b):
    return varint((field << 3) | 2) + varint(len(b)) + b


def reading(seq, timestamp_ns, gyro, acc, time_s=0.0):
    """One ImuReading: seq, timestamp_ns, gyro (rad/s) and acc (m/s^2) xyz, time_s (s)."""
    body = f_varint(1, seq) + f_varint(2, timestamp_ns)
    for i, v in enumerate(list(gyro) + list(acc)):
        body += f_double(3 + i, v)
    return body + f_double(11, time_s)


def packet(sensor_id, readings, eos=False):
    """One ImuPacket (version 1) of one sensor (str, or bytes for ids that are not UTF-8)."""
    sid = sensor_id if isinstance(sensor_id, bytes) else sensor_id.encode()
    b = f_varint(1, 1) + f_bytes(2, sid)
    for r in readings:
        b += f_bytes(3, r)
    if eos:
        b += f_varint(4, 1)
    return b


def free_udp_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port
