#!/usr/bin/env python3
"""Independent check of a synthetic MID-360 capture against its ground truth, with nothing but
the Python standard library (struct + zlib): pcap records -> Ethernet/IPv4/UDP (header and UDP
checksums verified) -> SDK2 packets (fact sheet A2/A3; CRC-32 verified) -> count, mm sums and
FNV-1a of the points with a return. Exit 0 when everything matches the truth JSON.
    python3 hil/captures/check_capture.py CAPTURE.pcap TRUTH.json"""
import json, struct, sys, zlib

def csum(b):
    if len(b) % 2: b += b'\0'
    s = sum(struct.unpack('!%dH' % (len(b) // 2), b))
    while s >> 16: s = (s & 0xFFFF) + (s >> 16)
    return s

def main(pcap, truth_path):
    truth = json.load(open(truth_path))
    data = open(pcap, 'rb').read()
    magic = struct.unpack('<I', data[:4])[0]
    assert magic in (0xA1B2C3D4, 0xA1B23C4D), 'not a little-endian pcap'
    nano = magic == 0xA1B23C4D
    assert struct.unpack('<I', data[20:24])[0] == 1, 'link type must be Ethernet'
    off, n, sx, sy, sz, fnv = 24, 0, 0, 0, 0, 14695981039346656037
    pkts = imu = 0
    last_t = -1
    while off < len(data):
        sec, frac, incl, orig = struct.unpack('<IIII', data[off:off + 16])
        t = sec * 10**9 + (frac if nano else frac * 1000)
        assert t >= last_t, 'records out of time order'
        last_t = t
        f = data[off + 16:off + 16 + incl]
        off += 16 + incl
        assert f[12:14] == b'\x08\x00'
        ip = f[14:34]
        assert csum(ip) == 0xFFFF, 'IPv4 header checksum'
        ulen = struct.unpack('!H', f[38:40])[0]
        udp = f[34:34 + ulen]
        pseudo = ip[12:20] + struct.pack('!BBH', 0, 17, ulen)
        assert csum(pseudo + udp) == 0xFFFF, 'UDP checksum'
        p = udp[8:]
        ver, length, ti, dot, cnt, frame, dtype, ttype = struct.unpack('<BHHHHBBB', p[:12])
        crc, ts = struct.unpack('<IQ', p[24:36])
        assert ver == 0 and length == len(p)
        assert crc == zlib.crc32(p[28:]), 'CRC-32'
        if dtype == 0:
            imu += 1
            continue
        assert dtype == 1 and len(p) == 36 + 14 * dot
        pkts += 1
        for i in range(dot):
            x, y, z, r, tag = struct.unpack('<iiiBB', p[36 + 14 * i:50 + 14 * i])
            if x == 0 and y == 0 and z == 0: continue
            n += 1; sx += x; sy += y; sz += z
            for v in (x, y, z):
                for byte in struct.pack('<i', v):
                    fnv = ((fnv ^ byte) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    got = dict(points=n, sum_x_mm=sx, sum_y_mm=sy, sum_z_mm=sz, fnv1a='0x%016x' % fnv, point_packets=pkts, imu_packets=imu)
    bad = {k: (v, truth[k]) for k, v in got.items() if truth[k] != v}
    print('check_capture:', got, 'MISMATCH ' + str(bad) if bad else 'matches truth')
    return 1 if bad else 0

if __name__ == '__main__':
    sys.exit(main(sys.argv[1], sys.argv[2]))
