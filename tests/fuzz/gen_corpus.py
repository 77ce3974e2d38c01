#!/usr/bin/env python3
"""Binary seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/), written with struct and
zlib only, so the seeds come from an encoder independent of ours. Layouts: MID-360 from
../shared/specs/lidar-and-can-protocols.md A2/A3/A2c, DroneCAN from its section B, the others from
the headers they name. Deterministic; rerun to refresh (files not written here are kept):
    python3 tests/fuzz/gen_corpus.py [tests/fuzz/corpus]
Names: valid_* / stream_* are well-formed inputs, bad_* must be refused, edge_* sit on a limit.
The MID-360 packet names are read by tests/livox/fuzz_corpus_test.cpp: valid_t<type>_n<points>_<tag>
(type in decimal, 17 = 0x11) parses with a correct CRC, bad_<why> is rejected."""
import os, random, struct, sys, zlib

# ---- MID-360 point/IMU packets (A2, A3) and control frames (A2c) -----------------------------

def packet(dtype, data, dot, udp=0, ti=1000, ts=123456789, crc=True, version=0, length=None):
    body_ts = struct.pack('<Q', ts) + data
    c = zlib.crc32(body_ts) if crc else 0
    length = 36 + len(data) if length is None else length
    return struct.pack('<BHHHHBBB12sI', version, length, ti, dot, udp, 0, dtype, 0, b'\0' * 12, c) + body_ts

def crc16_ccitt_false(b, c=0xFFFF):
    for x in b:
        c ^= x << 8
        for _ in range(8):
            c = ((c << 1) ^ 0x1021) & 0xFFFF if c & 0x8000 else (c << 1) & 0xFFFF
    return c

def command(cmd_id, data=b'', seq=1, cmd_type=0, sender=0):
    hdr = struct.pack('<BBHIHBB6s', 0xAA, 0, 24 + len(data), seq, cmd_id, cmd_type, sender, b'\0' * 6)
    return hdr + struct.pack('<HI', crc16_ccitt_false(hdr), zlib.crc32(data) if data else 0) + data

def cartesian_high(rnd, n):
    return b''.join(struct.pack('<iiiBB', rnd.randint(-40000, 40000), rnd.randint(-40000, 40000),
                                rnd.randint(-2000, 9000), rnd.randint(0, 255), rnd.randint(0, 63)) for _ in range(n))

def livox_packet(rnd):
    s = {}
    for n in (1, 17, 96):
        s[f'valid_t1_n{n}_a'] = packet(1, cartesian_high(rnd, n), n, udp=n)
        s[f'valid_t2_n{n}_a'] = packet(2, b''.join(struct.pack('<hhhBB', rnd.randint(-4000, 4000), rnd.randint(-4000, 4000), rnd.randint(-200, 900), rnd.randint(0, 255), 0) for _ in range(n)), n)
        s[f'valid_t3_n{n}_a'] = packet(3, b''.join(struct.pack('<IHHBB', rnd.randint(100, 70000), rnd.randint(0, 18000), rnd.randint(0, 36000), rnd.randint(0, 255), 0) for _ in range(n)), n)
    s['valid_t0_n1_imu'] = packet(0, struct.pack('<6f', 0.01, -0.02, 0.5, 0.0, 0.0, 1.0), 1)
    good = s['valid_t1_n17_a']
    s['bad_truncated'] = good[:-3]
    s['bad_oversized'] = good + b'\0\0'
    s['bad_crc'] = good[:40] + bytes([good[40] ^ 1]) + good[41:]
    s['bad_version'] = bytes([1]) + good[1:]
    s['bad_type'] = good[:10] + bytes([0x12]) + good[11:]
    s['bad_dotnum'] = good[:5] + struct.pack('<H', 18) + good[7:]
    s['bad_header_only'] = good[:36]
    s['bad_garbage'] = bytes(rnd.randint(0, 255) for _ in range(300))
    s['bad_timestamp'] = packet(1, cartesian_high(rnd, 4), 4, ts=1 << 62)
    # Streams (datagrams back to back): 100 ms windows, udp_cnt gaps and repeats, IMU in between.
    t0 = 1_000_000_000
    s['stream_windows'] = b''.join(packet(1, cartesian_high(rnd, 24), 24, udp=k, ts=t0 + k * 30_000_000, ti=100)
                                   for k in range(8))
    s['stream_gap_repeat'] = b''.join(packet(2, bytes(8 * 4), 4, udp=u, ts=t0 + u * 1_000_000)
                                      for u in (0, 1, 5, 5, 3, 0))
    s['stream_imu_points'] = b''.join(
        packet(0, struct.pack('<6f', 0.0, 0.0, 2.0, 0.0, 0.0, 1.0), 1, udp=k, ts=t0 + k * 5_000_000) +
        packet(1, cartesian_high(rnd, 8), 8, udp=k, ts=t0 + k * 5_000_000) for k in range(6))
    s['stream_time_reset'] = (packet(1, cartesian_high(rnd, 4), 4, udp=0, ts=5 * t0) +
                              packet(1, cartesian_high(rnd, 4), 4, udp=1, ts=t0))
    # Dual return (0x11, LivoxLidarDoubleEchoRawPoint): per shot two type-1 records; the name
    # counts returns (2 per shot). 49 shots is more than a packet carries.
    for shots in (1, 48):
        s[f'valid_t17_n{2 * shots}_a'] = packet(0x11, cartesian_high(rnd, 2 * shots), shots, udp=shots)
    s['bad_dual_dotnum'] = packet(0x11, cartesian_high(rnd, 98), 49)
    return s

def livox_control(rnd):
    s = {}
    s['cmd_discovery'] = command(0x0000)
    s['cmd_discovery_ack'] = command(0x0000, bytes(24), cmd_type=1, sender=1)
    kv = struct.pack('<HH', 2, 0) + struct.pack('<HH4sHH', 0x0006, 8, bytes([192, 168, 1, 5]), 56301, 56300) + struct.pack('<HHB', 0x001A, 1, 1)
    s['cmd_param_config'] = command(0x0100, kv, seq=2)
    s['valid_param_ack'] = command(0x0100, bytes([0, 0, 0]), seq=2, cmd_type=1, sender=1)
    s['edge_max_length'] = command(0x0101, bytes(rnd.randint(0, 255) for _ in range(1400 - 24)), seq=9)
    good = s['cmd_param_config']
    s['bad_header_crc'] = good[:8] + bytes([good[8] ^ 1]) + good[9:]
    s['bad_data_crc'] = good[:-1] + bytes([good[-1] ^ 1])
    s['bad_too_long'] = command(0x0101, bytes(1400 - 23))
    return s

# ---- DroneCAN payloads (B1/B2, "Serialization rules"): bit streams, least significant chunk first --

class Bits:
    def __init__(self):
        self.bits = []
    def put(self, value, width):
        value &= (1 << width) - 1
        done = 0
        while done < width:
            w = min(8, width - done)
            chunk = (value >> done) & ((1 << w) - 1)
            self.bits += [(chunk >> k) & 1 for k in range(w - 1, -1, -1)]
            done += w
    def bytes(self):
        b = self.bits + [0] * (-len(self.bits) % 8)
        return bytes(int(''.join(map(str, b[i:i + 8])), 2) for i in range(0, len(b), 8))

def raw_command(cmds, tao=True):
    b = Bits()
    if not tao:
        b.put(len(cmds), 5)
    for c in cmds:
        b.put(c, 14)
    return b.bytes()

def dronecan_raw_command(rnd):
    return {
        'valid_four': raw_command([1000, 2000, 3000, 4000]),
        'valid_extremes': raw_command([8191, -8192, 1]),
        'valid_twenty': raw_command([rnd.randint(-8192, 8191) for _ in range(20)]),
        'valid_fd_length': raw_command([100, -100, 0], tao=False),
        'edge_empty': b'',
        'edge_one_byte': b'\x7f',
        'bad_too_long': bytes(36),
        'bad_fd_length_31': bytes([0xF8]) + bytes(6),
    }

def esc_status(err, volt_h, curr_h, temp_h, rpm, power, index, pad=0):
    b = Bits()
    for v, w in ((err, 32), (volt_h, 16), (curr_h, 16), (temp_h, 16), (rpm, 18), (power, 7), (index, 5), (pad, 2)):
        b.put(v, w)
    return b.bytes()

def half(x):
    return struct.unpack('<H', struct.pack('<e', x))[0]

def dronecan_esc_status(rnd):
    return {
        'valid_spec_vector': bytes([0x05, 0x00, 0x00, 0x00, 0x00, 0x4c, 0x00, 0x41, 0xb0, 0x5c, 0xe0, 0x2e, 0x19, 0x04]),
        'valid_negative': esc_status(7, half(12.5), half(-1.0), half(298.25), -1000, 0, 3),
        'edge_nan_inf': esc_status(0xFFFFFFFF, 0x7E01, 0x7C00, 0xFC00, (1 << 17) - 1, 127, 31),
        'edge_subnormal_pad': esc_status(1, 0x0001, 0x8001, 0x03FF, -(1 << 17), 1, 0, pad=3),
        'bad_short': bytes(13),
        'bad_long': bytes(15),
    }

def node_status(uptime, health, mode, sub, vendor):
    b = Bits()
    for v, w in ((uptime, 32), (health, 2), (mode, 3), (sub, 3), (vendor, 16)):
        b.put(v, w)
    return b.bytes()

def dronecan_node_status(rnd):
    return {
        'valid_spec_vector': bytes([0x04, 0x03, 0x02, 0x01, 0x8D, 0x34, 0x12]),
        'valid_operational': node_status(3600, 0, 0, 0, 0),
        'edge_all_ones': bytes([0xFF] * 7),
        'bad_short': bytes(6),
        'bad_long': bytes(8),
    }

# ---- odometry stream records (tests/fuzz/fuzz_odometry_stream.cpp) ----------------------------

def odo_record(step_us10=1000, lag_us10=100, seq=1, flags=1, yaw=0, dxyz=(0, 0, 0), roll=0, raw_stamp=None):
    if raw_stamp is not None:
        return struct.pack('<HhbBqH', step_us10, lag_us10, seq, flags | 2, raw_stamp, 0)
    return struct.pack('<HhbBh3hH', step_us10, lag_us10, seq, flags, yaw, *dxyz, roll)

def odometry_stream(rnd):
    hover = [odo_record() for _ in range(12)]
    return {
        'stream_hover': b''.join(hover),
        'stream_moving': b''.join(odo_record(yaw=20, dxyz=(5, 2, 0), roll=10) for _ in range(20)),
        'stream_reorder_stale': b''.join(hover[:3] + [odo_record(seq=-1), odo_record(seq=0), odo_record(lag_us10=20000)]),
        'stream_jump_nan_crc': b''.join(hover[:3] + [odo_record(flags=33), odo_record(flags=17), odo_record(flags=5),
                                                     odo_record(flags=9)]),
        'stream_timeout': b''.join(hover[:3] + [odo_record(step_us10=30000)] + hover[:3]),
        'stream_raw_stamps': b''.join(hover[:2] + [odo_record(raw_stamp=1_000_200_000), odo_record(raw_stamp=0)]),
    }

# ---- pcap captures (libpcap file format, Ethernet link type 1) --------------------------------

def ip_checksum(h):
    s = sum(struct.unpack('>%dH' % (len(h) // 2), h))
    while s >> 16:
        s = (s & 0xFFFF) + (s >> 16)
    return ~s & 0xFFFF

def udp_frame(payload, src_ip=0xC0A8010C, dst_ip=0xC0A80132, sport=56300, dport=56301, flags_frag=0x4000, vlan=False,
              ip_id=1, proto=17):
    ip = struct.pack('>BBHHHBBHII', 0x45, 0, 28 + len(payload), ip_id, flags_frag, 64, proto, 0, src_ip, dst_ip)
    ip = ip[:10] + struct.pack('>H', ip_checksum(ip)) + ip[12:]
    udp = struct.pack('>HHHH', sport, dport, 8 + len(payload), 0)
    eth = bytes.fromhex('0242c0a80132') + bytes.fromhex('3c6a2c0e7e01')
    eth += (struct.pack('>HH', 0x8100, 5) if vlan else b'') + struct.pack('>H', 0x0800)
    return eth + ip + udp + payload

def pcap(records, nano=True, swapped=False, linktype=1, snaplen=65535):
    e = '>' if swapped else '<'
    magic = 0xA1B23C4D if nano else 0xA1B2C3D4
    out = struct.pack(e + 'IHHiIII', magic, 2, 4, 0, 0, snaplen, linktype)
    for sec, frac, frame, *orig in records:
        out += struct.pack(e + 'IIII', sec, frac, len(frame), orig[0] if orig else len(frame)) + frame
    return out

def pcap_reader(rnd):
    pts = [udp_frame(packet(1, cartesian_high(rnd, 6), 6, udp=k, ts=1_000_000_000 + k * 10_000_000), ip_id=k)
           for k in range(3)]
    imu = udp_frame(packet(0, struct.pack('<6f', 0.0, 0.0, 0.1, 0.0, 0.0, 1.0), 1), dport=56401)
    return {
        'valid_nano': pcap([(1, 100, pts[0]), (1, 10_000_100, pts[1]), (1, 20_000_100, imu)]),
        'valid_micro': pcap([(7, 999_999, pts[2])], nano=False),
        'valid_swapped': pcap([(3, 5, pts[0])], swapped=True),
        'valid_vlan_fragment': pcap([(1, 0, udp_frame(b'hello', vlan=True)), (1, 1, udp_frame(b'x' * 16, flags_frag=0x2000))]),
        'edge_snapped_record': pcap([(1, 0, pts[0][:40], len(pts[0])), (1, 1, pts[1])]),
        'edge_bad_ip_checksum': pcap([(1, 0, pts[0][:23] + b'\x06' + pts[0][24:])]),
        'edge_tcp': pcap([(1, 0, udp_frame(b'abc', proto=6))]),
        'bad_linktype': pcap([(1, 0, pts[0])], linktype=113),
        'bad_truncated_record': pcap([(1, 0, pts[0])])[:-10],
        'bad_header_only': pcap([])[:20],
    }

# ---- flight logs (hal/flight_log_format.hpp: "IRBLLOG2", u32 text length, text, u32 frame size,
# u32 CRC-32 of the header; frames of sync "IRBF", CRC-32 of bytes 8..127, u64 seq, record) ------

def log_record(stamp, kind, robot, seq, values):
    return struct.pack('<qHHI12d', stamp, kind, robot, seq, *values)

def log_frame(seq, record):
    body = struct.pack('<Q', seq) + record
    return b'IRBF' + struct.pack('<I', zlib.crc32(body)) + body

def flight_log_file(header, frames, fsize=128, magic=b'IRBLLOG2'):
    h = header.encode()
    head = magic + struct.pack('<I', len(h)) + h + struct.pack('<I', fsize)
    return head + struct.pack('<I', zlib.crc32(head)) + b''.join(frames)

def flight_log(rnd):
    recs = [log_record(1_000_000 * k, k % 4 + 1, 1, k, [0.5 * k + i for i in range(12)]) for k in range(6)]
    frames = [log_frame(k, r) for k, r in enumerate(recs)]
    flipped = bytearray(flight_log_file('x', frames))
    flipped[-3 * 128 + 40] ^= 0x04
    return {
        'valid_six_records': flight_log_file('irbl-flight 0.1.0 (test)', frames),
        'valid_empty_header': flight_log_file('', frames[:1]),
        'edge_torn_tail': flight_log_file('x', frames)[:-7],
        'edge_no_records': flight_log_file('header only', []),
        'edge_flipped_bit': bytes(flipped),
        'edge_gap': flight_log_file('gap', frames[:2] + frames[4:]),
        'edge_stray_bytes': flight_log_file('stray', frames[:3]) + b'IRBF\0\1' + b''.join(frames[3:]),
        'edge_damaged_then_torn': flight_log_file('', frames[:5]) + frames[5][:50] + frames[5][:90],
        'bad_magic': b'XRBLLOG2' + flight_log_file('', frames)[8:],
        'bad_old_format': b'IRBLLOG1' + struct.pack('<I', 0) + struct.pack('<I', 112) + b''.join(recs),
        'bad_record_size': flight_log_file('', frames, fsize=112),
        'bad_header_crc': flight_log_file('crc', frames)[:-6 * 128 - 1] + b'\xff' + b''.join(frames),
        'bad_header_length': b'IRBLLOG2' + struct.pack('<I', (1 << 20) + 1),
        'bad_truncated_header': flight_log_file('a long header', [])[:16],
    }

GENERATORS = {
    'livox_packet': livox_packet, 'livox_control': livox_control,
    'dronecan_raw_command': dronecan_raw_command, 'dronecan_esc_status': dronecan_esc_status,
    'dronecan_node_status': dronecan_node_status, 'odometry_stream': odometry_stream,
    'pcap_reader': pcap_reader, 'flight_log': flight_log,
}

def main(root):
    for target, gen in GENERATORS.items():
        out = os.path.join(root, target)
        os.makedirs(out, exist_ok=True)
        for name, b in gen(random.Random(8)).items():
            with open(os.path.join(out, name), 'wb') as f:
                f.write(b)

if __name__ == '__main__':
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), 'corpus'))
