"""Independent reader of the binary flight log (format 2, hal/flight_log_format.hpp) for the
flight log tests: Python struct and zlib.crc32 only, strict (frames at fixed 128-byte slots after
the header, as the writer lays them out), so it checks the C++ reader rather than repeating it."""
import struct
import zlib

FRAME = 128
RECORD = struct.Struct('<qHHI12d')  # hal::LogRecord: stamp_ns, kind, robot, seq, values[12]


def read(path):
    """Returns (header_text, frames, bad, tail): frames lists (seq, stamp_ns, kind, producer_seq,
    values) for every slot whose sync word and CRC hold, bad counts the slots that do not, tail is
    the byte count after the last whole slot. Raises ValueError on a header it refuses."""
    b = open(path, 'rb').read()
    if len(b) < 12 or b[:8] != b'IRBLLOG2':
        raise ValueError(f'not a format-2 flight log header ({len(b)} bytes)')
    (tlen,) = struct.unpack_from('<I', b, 8)
    head = 12 + tlen + 8
    if len(b) < head:
        raise ValueError('truncated header')
    (fsize, crc) = struct.unpack_from('<II', b, 12 + tlen)
    if fsize != FRAME or crc != zlib.crc32(b[:12 + tlen + 4]):
        raise ValueError('bad frame size or header CRC')
    frames, bad = [], 0
    n = (len(b) - head) // FRAME
    for i in range(n):
        f = b[head + i * FRAME: head + (i + 1) * FRAME]
        (crc,) = struct.unpack_from('<I', f, 4)
        if f[:4] != b'IRBF' or crc != zlib.crc32(f[8:]):
            bad += 1
            continue
        (seq,) = struct.unpack_from('<Q', f, 8)
        stamp, kind, _robot, pseq, *values = RECORD.unpack_from(f, 16)
        frames.append((seq, stamp, kind, pseq, values))
    return b[12:12 + tlen].decode(errors='replace'), frames, bad, len(b) - head - n * FRAME
