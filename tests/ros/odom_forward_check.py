#!/usr/bin/python3
"""Checks irbl-odom-forward against an independent computation: receives its UDP datagrams,
decodes them with struct and zlib.crc32 (and checks the HMAC with hmac/hashlib when given the key),
reads the same nav_msgs/Odometry from the bag with Python's rosbag, re-expresses each through the
extrinsic and the world transform with its own quaternion algebra, and compares message by message.

  odom_forward_check.py BAG TOPIC PORT EXTRINSIC WORLD [--key FILE] [--idle S]
EXTRINSIC/WORLD: x,y,z,roll,pitch,yaw (m, deg) as given to the forwarder."""
import hashlib
import hmac
import math
import socket
import struct
import sys
import zlib

import rosbag


def qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def qconj(q):
    return (q[0], -q[1], -q[2], -q[3])


def rot(q, v):
    return qmul(qmul(q, (0.0, *v)), qconj(q))[1:]


def from_rpy(text):
    x, y, z, r, p, yw = (float(s) for s in text.split(","))
    h = lambda a: math.radians(a) / 2
    qz = (math.cos(h(yw)), 0, 0, math.sin(h(yw)))
    qy = (math.cos(h(p)), 0, math.sin(h(p)), 0)
    qx = (math.cos(h(r)), math.sin(h(r)), 0, 0)
    return (x, y, z), qmul(qmul(qz, qy), qx)


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def expected(msg, t_bs, q_bs, t_mo, q_mo):
    p = msg.pose.pose.position
    o = msg.pose.pose.orientation
    q_ws = (o.w, o.x, o.y, o.z)
    n = math.sqrt(sum(c * c for c in q_ws))
    q_ws = tuple(c / n for c in q_ws)
    l, a = msg.twist.twist.linear, msg.twist.twist.angular
    v_w = rot(q_ws, (l.x, l.y, l.z))  # nav_msgs: twist in the child frame
    w_s = (a.x, a.y, a.z)
    q_wb = qmul(q_ws, qconj(q_bs))
    p_wb = sub((p.x, p.y, p.z), rot(q_wb, t_bs))
    v_wb = add(v_w, cross(rot(q_ws, w_s), sub(p_wb, (p.x, p.y, p.z))))
    return (add(rot(q_mo, p_wb), t_mo), qmul(q_mo, q_wb), rot(q_mo, v_wb), rot(q_bs, w_s))


def main():
    bag, topic, port, ext, world = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5]
    key = open(sys.argv[sys.argv.index("--key") + 1], "rb").read() if "--key" in sys.argv else None
    idle = float(sys.argv[sys.argv.index("--idle") + 1]) if "--idle" in sys.argv else 8.0
    t_bs, q_bs = from_rpy(ext)
    t_mo, q_mo = from_rpy(world)
    msgs = [m for _, m, _ in rosbag.Bag(bag).read_messages(topics=[topic])]
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 22)
    s.bind(("127.0.0.1", port))
    print("ready", flush=True)
    s.settimeout(60.0)  # the first message: roscore, the forwarder and rosbag play start first
    got = []
    while True:
        try:
            d = s.recv(4096)
        except socket.timeout:
            break
        s.settimeout(idle)
        got.append(d)
    bad = []
    prev_counter = 0
    worst = [0.0, 0.0, 0.0, 0.0]
    for i, d in enumerate(got):
        signed = len(d) == 196
        if len(d) != (196 if key else 172):
            bad.append(f"datagram {i}: {len(d)} bytes")
            continue
        if zlib.crc32(d[:168]) & 0xFFFFFFFF != struct.unpack_from("<I", d, 168)[0]:
            bad.append(f"datagram {i}: bad CRC")
        if signed:
            counter = struct.unpack_from("<Q", d, 172)[0]
            if hmac.new(key, d[:180], hashlib.sha256).digest()[:16] != d[180:196]:
                bad.append(f"datagram {i}: bad tag")
            if counter <= prev_counter:
                bad.append(f"datagram {i}: counter did not rise")
            prev_counter = counter
        magic, ver, flags, length, seq, stamp = struct.unpack_from("<IBBHIq", d, 0)
        pos = struct.unpack_from("<3d", d, 20)
        vel = struct.unpack_from("<3f", d, 44)
        q = struct.unpack_from("<4f", d, 56)
        rate = struct.unpack_from("<3f", d, 72)
        if magic != 0x4F425249 or ver != 1 or seq != i:
            bad.append(f"datagram {i}: magic {magic:#x} version {ver} sequence {seq}")
        if i >= len(msgs):
            continue
        ep, eq, ev, er = expected(msgs[i], t_bs, q_bs, t_mo, q_mo)
        n = math.sqrt(sum(c * c for c in q))
        qe = qmul(qconj(eq), tuple(c / n for c in q))  # the rotation between them; atan2 stays exact near 0
        angle = 2 * math.atan2(math.sqrt(sum(c * c for c in qe[1:])), abs(qe[0]))
        errs = [max(abs(a - b) for a, b in zip(pos, ep)), angle,
                max(abs(a - b) for a, b in zip(vel, ev)), max(abs(a - b) for a, b in zip(rate, er))]
        worst = [max(w, e) for w, e in zip(worst, errs)]
    if len(got) != len(msgs):
        bad.append(f"{len(got)} datagrams for {len(msgs)} messages in the bag")
    # Position is f64 on the wire; attitude, velocity and rate are f32.
    for name, w, tol in zip(("position m", "attitude rad", "velocity m/s", "rate rad/s"), worst, (1e-9, 1e-5, 1e-5, 1e-5)):
        print(f"worst {name}: {w:.3g} (tolerance {tol:g})")
        if w > tol:
            bad.append(f"{name} off by {w:.3g}")
    print(f"{len(got)} datagrams, {len(msgs)} messages in the bag")
    if bad:
        print("FAIL: " + "; ".join(bad[:10]))
        sys.exit(1)
    print("OK")


if __name__ == "__main__":
    main()
