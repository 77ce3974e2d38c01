#!/usr/bin/env python3
"""Fake Livox MID-360 for the preflight discovery test: answers every discovery request
(cmd_id 0x0000, REQ) on UDP 56000 with an ACK broadcast to port 56001, as the spec says the
sensor does (shared/specs/lidar-and-can-protocols.md A1, frame layout A2c). The CRCs come from
Python's own binascii.crc_hqx (CRC-CCITT, init 0xFFFF = CRC-16/CCITT-FALSE) and zlib.crc32, an
encoder independent of the C++ one. Usage: fake_livox.py BROADCAST_IP [--corrupt]"""
import binascii
import socket
import struct
import sys
import zlib

bcast = sys.argv[1]
corrupt = "--corrupt" in sys.argv
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
s.setsockopt(socket.SOL_SOCKET, socket.SO_BROADCAST, 1)
s.bind(("0.0.0.0", 56000))
print("fake_livox: listening", flush=True)
while True:
    req, src = s.recvfrom(2048)
    if len(req) < 24 or req[0] != 0xAA:
        continue
    if binascii.crc_hqx(req[:18], 0xFFFF) != struct.unpack_from("<H", req, 18)[0]:
        continue
    seq, cmd, ctype = struct.unpack_from("<IHB", req, 4)
    if cmd != 0 or ctype != 0:
        continue
    # Data: ret_code, dev_type 9 (MID-360, A1), a serial number and the sensor's IP.
    data = bytes([0, 9]) + b"FAKE0000000000" + socket.inet_aton("192.168.1.12") + struct.pack("<H", 56100)
    head = struct.pack("<BBHIHBB6s", 0xAA, 0, 24 + len(data), seq, 0, 1, 1, b"\0" * 6)
    crc16 = binascii.crc_hqx(head, 0xFFFF)
    crc32 = zlib.crc32(data) & 0xFFFFFFFF
    if corrupt:
        crc32 ^= 1
    frame = head + struct.pack("<HI", crc16, crc32) + data
    s.sendto(frame, (bcast, 56001))
    print(f"fake_livox: answered seq {seq:#x} from {src[0]}", flush=True)
