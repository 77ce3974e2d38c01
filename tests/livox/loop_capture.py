#!/usr/bin/env python3
"""Writes N passes of a MID-360 capture back to back as one continuous stream, for burst tests
with tcpreplay: pass k has its record times and packet timestamps 1.3 s x k later, IMU udp_cnt
going on (point udp_cnt starts again at every 100 ms frame, so at every pass), with the packet
CRC-32 redone (fact sheet A2: over bytes 28..length) and
the UDP checksum set to 0 ("none", RFC 768). Standard library only.
    loop_capture.py IN.pcap OUT.pcap N"""
import struct, sys, zlib

SHIFT_NS = 1_300_000_000

def main(src, dst, passes):
    data = open(src, 'rb').read()
    magic = struct.unpack('<I', data[:4])[0]
    assert magic in (0xA1B2C3D4, 0xA1B23C4D), 'not a little-endian pcap'
    nano = magic == 0xA1B23C4D
    records, off = [], 24
    while off < len(data):
        sec, frac, incl, orig = struct.unpack('<IIII', data[off:off + 16])
        records.append((sec * 10**9 + (frac if nano else frac * 1000), data[off + 16:off + 16 + incl], orig))
        off += 16 + incl
    per_stream = {}
    for _, f, _ in records:
        dtype = f[42 + 10]
        per_stream[dtype == 0] = per_stream.get(dtype == 0, 0) + 1
    out = [data[:24]]
    for k in range(passes):
        for t, f, orig in records:
            f = bytearray(f)
            p = 42  # Ethernet 14 + IPv4 20 (no options in these captures) + UDP 8
            assert f[12:14] == b'\x08\x00' and f[14] == 0x45 and f[23] == 17
            if f[p + 10] == 0:
                cnt = (struct.unpack_from('<H', f, p + 7)[0] + k * per_stream[True]) & 0xFFFF
                struct.pack_into('<H', f, p + 7, cnt)
            ts = struct.unpack_from('<Q', f, p + 28)[0] + k * SHIFT_NS
            struct.pack_into('<Q', f, p + 28, ts)
            if struct.unpack_from('<I', f, p + 24)[0] != 0:
                struct.pack_into('<I', f, p + 24, zlib.crc32(bytes(f[p + 28:])))
            struct.pack_into('!H', f, 40, 0)
            t2 = t + k * SHIFT_NS
            frac = t2 % 10**9 if nano else (t2 % 10**9) // 1000
            out.append(struct.pack('<IIII', t2 // 10**9, frac, len(f), orig) + bytes(f))
    open(dst, 'wb').write(b''.join(out))

if __name__ == '__main__':
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]))
