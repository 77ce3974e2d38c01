#!/usr/bin/env python3
"""Fake Livox MID-360 for the preflight discovery test: answers every discovery request
(cmd_id 0x0000, REQ) on UDP 56000 with an ACK from its port 56000 back to the requester, as a
MID-360 answers Livox-SDK2 (host_ip:56000; shared/specs/lidar-and-can-protocols.md A1, frame
layout A2c). The ACK data is DetectionData {ret_code, dev_type 9, sn[16], lidar_ip[4], cmd_port}.
The CRCs come from Python's own binascii.crc_hqx (CRC-CCITT, init 0xFFFF = CRC-16/CCITT-FALSE)
and zlib.crc32, an encoder independent of the C++ one. Usage: fake_livox.py SENSOR_IP [--corrupt] [--boot-delay S] (silent for S seconds, as a MID-360
still booting)"""
import binascii
import socket
import struct
import sys
import time
import zlib

sensor_ip = sys.argv[1]
corrupt = "--corrupt" in sys.argv
boot_delay = float(sys.argv[sys.argv.index("--boot-delay") + 1]) if "--boot-delay" in sys.argv else 0.0
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
s.setsockopt(socket.SOL_SOCKET, socket.SO_BROADCAST, 1)
s.bind(("0.0.0.0", 56000))  # discovery arrives as a broadcast
print("fake_livox: listening", flush=True)
ready = time.monotonic() + boot_delay
while True:
    req, src = s.recvfrom(2048)
    if time.monotonic() < ready:
        print(f"fake_livox: booting, ignored a request from {src[0]}", flush=True)
        continue
    if len(req) < 24 or req[0] != 0xAA:
        continue
    if binascii.crc_hqx(req[:18], 0xFFFF) != struct.unpack_from("<H", req, 18)[0]:
        continue
    seq, cmd, ctype = struct.unpack_from("<IHB", req, 4)
    if cmd != 0 or ctype != 0:
        continue
    sn = b"FAKE0000000000".ljust(16, b"\0")
    data = bytes([0, 9]) + sn + socket.inet_aton(sensor_ip) + struct.pack("<H", 56100)
    head = struct.pack("<BBHIHBB6s", 0xAA, 0, 24 + len(data), seq, 0, 1, 1, b"\0" * 6)
    crc16 = binascii.crc_hqx(head, 0xFFFF)
    crc32 = zlib.crc32(data) & 0xFFFFFFFF
    if corrupt:
        crc32 ^= 1
    frame = head + struct.pack("<HI", crc16, crc32) + data
    s.sendto(frame, src)
    print(f"fake_livox: answered seq {seq:#x} from {src[0]}:{src[1]}", flush=True)
