#!/usr/bin/env python3
"""Seed corpus for fuzz_livox_parser, written with struct + zlib (independent of our encoder).
Layout from ../shared/specs/lidar-and-can-protocols.md A2/A3/A2c. Deterministic; rerun to refresh:
    python3 hal/livox/fuzz/gen_corpus.py hal/livox/fuzz/corpus
Names: valid_t<type>_n<points>_<tag> (parse with a correct CRC), bad_<why> (must be rejected)."""
import os, random, struct, sys, zlib

def packet(dtype, data, dot, udp=0, ti=1000, ts=123456789, crc=True, version=0, length=None):
    body_ts = struct.pack('<Q', ts) + data
    c = zlib.crc32(body_ts) if crc else 0
    length = 36 + len(data) if length is None else length
    return struct.pack('<BHHHHBBB12sI', version, length, ti, dot, udp, 0, dtype, 0, b'\0' * 12, c) + body_ts

def crc16(b):
    c = 0xFFFF
    for x in b:
        c ^= x << 8
        for _ in range(8):
            c = ((c << 1) ^ 0x1021) & 0xFFFF if c & 0x8000 else (c << 1) & 0xFFFF
    return c

def command(cmd_id, data=b'', seq=1, cmd_type=0, sender=0):
    hdr = struct.pack('<BBHIHBB6s', 0xAA, 0, 24 + len(data), seq, cmd_id, cmd_type, sender, b'\0' * 6)
    return hdr + struct.pack('<HI', crc16(hdr), zlib.crc32(data) if data else 0) + data

def main(out):
    os.makedirs(out, exist_ok=True)
    rnd = random.Random(8)
    seeds = {}
    for n in (1, 17, 96):
        seeds[f'valid_t1_n{n}_a'] = packet(1, b''.join(struct.pack('<iiiBB', rnd.randint(-40000, 40000), rnd.randint(-40000, 40000), rnd.randint(-2000, 9000), rnd.randint(0, 255), rnd.randint(0, 63)) for _ in range(n)), n, udp=n)
        seeds[f'valid_t2_n{n}_a'] = packet(2, b''.join(struct.pack('<hhhBB', rnd.randint(-4000, 4000), rnd.randint(-4000, 4000), rnd.randint(-200, 900), rnd.randint(0, 255), 0) for _ in range(n)), n)
        seeds[f'valid_t3_n{n}_a'] = packet(3, b''.join(struct.pack('<IHHBB', rnd.randint(100, 70000), rnd.randint(0, 18000), rnd.randint(0, 36000), rnd.randint(0, 255), 0) for _ in range(n)), n)
    seeds['valid_t0_n1_imu'] = packet(0, struct.pack('<6f', 0.01, -0.02, 0.5, 0.0, 0.0, 1.0), 1)
    good = seeds['valid_t1_n17_a']
    seeds['bad_truncated'] = good[:-3]
    seeds['bad_oversized'] = good + b'\0\0'
    seeds['bad_crc'] = good[:40] + bytes([good[40] ^ 1]) + good[41:]
    seeds['bad_version'] = bytes([1]) + good[1:]
    seeds['bad_type'] = good[:10] + bytes([0x11]) + good[11:]
    seeds['bad_dotnum'] = good[:5] + struct.pack('<H', 18) + good[7:]
    seeds['bad_header_only'] = good[:36]
    seeds['bad_garbage'] = bytes(rnd.randint(0, 255) for _ in range(300))
    seeds['cmd_discovery'] = command(0x0000)
    seeds['cmd_discovery_ack'] = command(0x0000, bytes(24), cmd_type=1, sender=1)
    kv = struct.pack('<HH', 2, 0) + struct.pack('<HH4sHH', 0x0006, 8, bytes([192, 168, 1, 5]), 56301, 56300) + struct.pack('<HHB', 0x001A, 1, 1)
    seeds['cmd_param_config'] = command(0x0100, kv, seq=2)
    for name, b in seeds.items():
        with open(os.path.join(out, name), 'wb') as f:
            f.write(b)

if __name__ == '__main__':
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), 'corpus'))
