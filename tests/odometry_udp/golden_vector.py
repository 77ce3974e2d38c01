#!/usr/bin/env python3
"""Independent encoder of the external odometry message (layout in
hal/odometry_udp/include/irbl/hal/odometry_udp/odometry_message.hpp), written with Python's struct
and zlib.crc32. Prints the C++ byte array used by odometry_message_test.cpp, and with --corpus DIR
writes the fuzz seed corpus, tests/fuzz/corpus/odometry_message (valid messages and typical broken
ones)."""
import struct
import sys
import zlib

def encode(seq, stamp, pos, vel, quat, rate, cov, cov_valid=True, version=1, flags=None, length=172):
    f = (1 if cov_valid else 0) if flags is None else flags
    body = struct.pack("<IBBHIq3d3f4f3f21f", 0x4F425249, version, f, length, seq, stamp, *pos, *vel, *quat, *rate, *cov)
    assert len(body) == 168
    return body + struct.pack("<I", zlib.crc32(body) & 0xFFFFFFFF)

COV = [0.0] * 21
for i, v in zip((0, 6, 11, 15, 18, 20), (0.01, 0.02, 0.03, 0.001, 0.002, 0.003)):
    COV[i] = v
GOLDEN = encode(0x01020304, 123456789012345, (1.5, -2.25, 3.125), (0.5, -0.25, 0.125),
                (0.7071067811865476, 0.0, 0.0, 0.7071067811865476), (0.01, 0.02, -0.5), COV)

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
        }
        for name, data in seeds.items():
            open(f"{d}/{name}.bin", "wb").write(data)
    else:
        print(", ".join(f"0x{b:02x}" for b in GOLDEN))
