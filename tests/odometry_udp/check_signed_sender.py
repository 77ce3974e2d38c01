#!/usr/bin/env python3
"""irbl-odom-send --key against an independent verifier: Python's hmac/hashlib (OpenSSL) and
struct/zlib read every datagram. Each must be 196 bytes with flag bit 1, a valid CRC-32, a rising
counter, and a tag equal to the first 16 bytes of HMAC-SHA256(key, bytes 0..179); --fault tag
must break exactly the tag of message K, --fault replay must resend message K-1 unchanged.
Usage: check_signed_sender.py IRBL_ODOM_SEND"""
import hashlib
import hmac
import os
import socket
import struct
import subprocess
import sys
import tempfile
import zlib

send = sys.argv[1]
bad = []
with tempfile.TemporaryDirectory() as d:
    key_path = os.path.join(d, "odometry.key")
    key = os.urandom(32)
    with open(key_path, "wb") as f:
        f.write(key)
    os.chmod(key_path, 0o600)
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind(("127.0.0.1", 0))
    rx.settimeout(2)
    port = rx.getsockname()[1]
    for fault in ("none", "tag", "replay"):
        subprocess.run([send, "--to", f"127.0.0.1:{port}", "--rate", "1000", "--count", "20", "--key", key_path,
                        "--fault", fault, "--fault-at", "7"], check=True, capture_output=True)
        seen = []
        for i in range(20):
            b, _ = rx.recvfrom(4096)
            seen.append(b)
            if len(b) != 196 or b[:4] != b"IRBO" or not b[5] & 2 or struct.unpack("<H", b[6:8])[0] != 196:
                bad.append(f"{fault} #{i}: not a signed datagram ({len(b)} bytes)")
                continue
            if struct.unpack("<I", b[168:172])[0] != zlib.crc32(b[:168]):
                bad.append(f"{fault} #{i}: bad CRC")
            tag_ok = hmac.compare_digest(hmac.new(key, b[:180], hashlib.sha256).digest()[:16], b[180:])
            if tag_ok != (fault != "tag" or i != 7):
                bad.append(f"{fault} #{i}: tag {'valid' if tag_ok else 'invalid'}")
        counters = [struct.unpack("<Q", b[172:180])[0] for b in seen]
        for i in range(1, 20):
            replayed = fault == "replay" and i == 7
            if replayed and seen[i] != seen[i - 1]:
                bad.append("replay: message 7 is not message 6 again")
            if not replayed and counters[i] <= max(counters[:i]):
                bad.append(f"{fault} #{i}: counter {counters[i]} not above {max(counters[:i])}")
        print(f"--fault {fault}: 20 datagrams, counters {counters[0]}..{counters[-1]}")
if bad:
    print("FAIL: " + "; ".join(bad))
    sys.exit(1)
print("OK: irbl-odom-send --key signs as the protocol says (checked with Python hmac/hashlib)")
