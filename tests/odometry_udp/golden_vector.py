#!/usr/bin/env python3
"""Independent encoder of the external odometry message (layout in
hal/odometry_udp/include/irbl/hal/odometry_udp/odometry_message.hpp), written with Python's struct
and zlib.crc32, and of the signed one with hmac + hashlib (OpenSSL's HMAC-SHA256, not libsodium).
Prints the C++ byte array used by odometry_message_test.cpp (--signed: the signed golden datagram
of odometry_auth_test.cpp), and with --corpus DIR writes the fuzz seed corpus,
tests/fuzz/corpus/odometry_message (valid messages and typical broken ones)."""
import hashlib
import hmac
import struct
import sys
import zlib

def encode(seq, stamp, pos, vel, quat, rate, cov, cov_valid=True, version=1, flags=None, length=172):
    f = (1 if cov_valid else 0) if flags is None else flags
    body = struct.pack("<IBBHIq3d3f4f3f21f", 0x4F425249, version, f, length, seq, stamp, *pos, *vel, *quat, *rate, *cov)
    assert len(body) == 168
    return body + struct.pack("<I", zlib.crc32(body) & 0xFFFFFFFF)

# Signed: flag bit 1, length 196, then u64 counter and the first 16 bytes of HMAC-SHA256(key, bytes 0..179).
KEY = bytes(range(0xA0, 0xC0))  # 32 bytes, the tests' key

def sign(unsigned, counter, key=KEY):
    flags = unsigned[5] | 2
    head = unsigned[:5] + bytes([flags]) + struct.pack("<H", 196) + unsigned[8:168]
    mac_input = head + struct.pack("<I", zlib.crc32(head) & 0xFFFFFFFF) + struct.pack("<Q", counter)
    assert len(mac_input) == 180
    return mac_input + hmac.new(key, mac_input, hashlib.sha256).digest()[:16]

COV = [0.0] * 21
for i, v in zip((0, 6, 11, 15, 18, 20), (0.01, 0.02, 0.03, 0.001, 0.002, 0.003)):
    COV[i] = v
GOLDEN = encode(0x01020304, 123456789012345, (1.5, -2.25, 3.125), (0.5, -0.25, 0.125),
                (0.7071067811865476, 0.0, 0.0, 0.7071067811865476), (0.01, 0.02, -0.5), COV)
SIGNED_COUNTER = 1_700_000_000_123_456_789  # ns since 1970, as irbl-odom-send counts
SIGNED_GOLDEN = sign(GOLDEN, SIGNED_COUNTER)

if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--corpus":
        d = sys.argv[2]
        seeds = {
            "valid": GOLDEN,
            "valid_nocov": encode(7, 1000, (0, 0, 1.5), (0, 0, 0), (1, 0, 0, 0), (0, 0, 0), [0.0] * 21, cov_valid=False),
            "bad_crc": GOLDEN[:40] + bytes([GOLDEN[40] ^ 1]) + GOLDEN[41:],
            "truncated": GOLDEN[:100],
            "header_only": GOLDEN[:8],
            "bad_version": encode(1, 1, (0, 0, 0), (0, 0, 0), (1, 0, 0, 0), (0, 0, 0), [0.0] * 21, version=2),
            "bad_length": encode(1, 1, (0, 0, 0), (0, 0, 0), (1, 0, 0, 0), (0, 0, 0), [0.0] * 21, length=200),
            "nan_position": encode(1, 1, (float("nan"), 0, 0), (0, 0, 0), (1, 0, 0, 0), (0, 0, 0), [0.0] * 21),
            "bad_quaternion": encode(1, 1, (0, 0, 0), (0, 0, 0), (0.5, 0, 0, 0), (0, 0, 0), [0.0] * 21),
            "empty": b"",
            "signed_valid": SIGNED_GOLDEN,
            "signed_nocov": sign(encode(7, 1000, (0, 0, 1.5), (0, 0, 0), (1, 0, 0, 0), (0, 0, 0), [0.0] * 21,
                                        cov_valid=False), 1),
            "signed_bad_tag": SIGNED_GOLDEN[:190] + bytes([SIGNED_GOLDEN[190] ^ 0x80]) + SIGNED_GOLDEN[191:],
            "signed_truncated": SIGNED_GOLDEN[:180],
            "signed_counter_max": sign(GOLDEN, 2**64 - 1),
            "signed_short_length": SIGNED_GOLDEN[:6] + struct.pack("<H", 172) + SIGNED_GOLDEN[8:],
        }
        for name, data in seeds.items():
            open(f"{d}/{name}.bin", "wb").write(data)
    elif len(sys.argv) > 1 and sys.argv[1] == "--signed":
        print(", ".join(f"0x{b:02x}" for b in SIGNED_GOLDEN))
    else:
        print(", ".join(f"0x{b:02x}" for b in GOLDEN))
