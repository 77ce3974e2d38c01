#!/usr/bin/env python3
"""kill -9 campaign of the flight log: SITL flights of `irbl-flight --hal sim --log F` killed with
SIGKILL at random moments, each log then read by irbl-logconv --summary and by an independent
reader (flight_log_file.py: struct + zlib.crc32).

Clock: the record stamps are the RT executive's wake-up times on CLOCK_MONOTONIC, and SITL runs on
that same clock in real time (the sim world sleeps to it), so they compare directly with this
script's time.monotonic_ns(). The test checks it: the first stamp is after the spawn and no stamp
is later than the kill (5 ms slack for the signal's delivery).

Per kill, checks: irbl-logconv reads the log (exit 0) and recovers exactly the whole frames the
independent reader finds, all of them good (a kill does not damage what reached the kernel),
writer sequence numbers 0..n-1 without gaps, each producer's own count without gaps (no record lost
in the middle), a torn tail shorter than a frame and named the same by both readers, and the
newest record at most 100 ms older than the kill. Every tenth kill lands in the start-up instead
(0-0.25 s after the log file appears): then the log may be empty, header-only or hold a few
records, and irbl-logconv must refuse it as a truncated header or read it, never crash.

usage: check_log_kill.py FLIGHT LOGCONV WORKDIR [--kills N] [--seed S] [--max-loss-ms MS]"""
import argparse
import json
import os
import random
import signal
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import flight_log_file  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument('flight')
ap.add_argument('logconv')
ap.add_argument('workdir')
ap.add_argument('--kills', type=int, default=10)
ap.add_argument('--seed', type=int, default=1)
ap.add_argument('--max-loss-ms', type=float, default=100.0)
ap.add_argument('--max-flight-s', type=float, default=4.0, help='latest kill after the first record')
args = ap.parse_args()
os.makedirs(args.workdir, exist_ok=True)
rnd = random.Random(args.seed)
bad = []
losses, recovered, torn_sizes, early = [], [], [], []
PRODUCERS = {1: 'map', 2: 'cell', 3: 'attitude', 4: 'attitude'}  # kind -> producer (LogKind)


def logconv_summary(path):
    p = subprocess.run([args.logconv, path, '--summary'], capture_output=True, text=True, timeout=60)
    if p.returncode not in (0, 1):
        return p.returncode, None, p.stderr
    try:
        return p.returncode, json.loads(p.stdout), p.stderr
    except json.JSONDecodeError:
        return p.returncode, None, p.stderr


def has_a_frame(path):
    try:
        return flight_log_file.read(path)[1] != []
    except (OSError, ValueError):
        return False


for k in range(args.kills):
    path = os.path.join(args.workdir, f'kill_{k}.bin')
    if os.path.exists(path):
        os.remove(path)
    is_early = k % 10 == 9
    err = open(os.path.join(args.workdir, f'kill_{k}.err'), 'w')
    t_spawn = time.monotonic_ns()
    p = subprocess.Popen([args.flight, '--hal', 'sim', '--scenario', 'forest', '--robots', '1', '--seed',
                          str(k + 1), '--duration', '120', '--log', path], stdout=subprocess.DEVNULL, stderr=err)
    if is_early:
        deadline = time.monotonic() + 120
        while not os.path.exists(path) and time.monotonic() < deadline and p.poll() is None:
            time.sleep(0.001)
        time.sleep(rnd.uniform(0.0, 0.25))
    else:
        deadline = time.monotonic() + 120
        while not has_a_frame(path) and time.monotonic() < deadline and p.poll() is None:
            time.sleep(0.005)
        time.sleep(rnd.uniform(0.0, args.max_flight_s))
    t_kill = time.monotonic_ns()
    p.send_signal(signal.SIGKILL)
    p.wait()
    err.close()
    tag = f'kill {k}'
    if p.returncode != -signal.SIGKILL:
        bad.append(f'{tag}: irbl-flight ended with {p.returncode} before the kill (see {err.name})')
        continue
    rc, summ, stderr = logconv_summary(path) if os.path.exists(path) else (None, None, '')
    if is_early:
        # Start-up: no file, an empty or header-only file, or records: refused with a name or read.
        if rc is None:
            early.append('no file')
        elif summ is None:
            bad.append(f'{tag} (early): irbl-logconv failed with {rc}: {stderr.strip()}')
        elif rc == 1:
            early.append(summ['error'])
            if summ['error'] not in ('truncated_header',):
                bad.append(f'{tag} (early): refused as {summ["error"]}: {summ.get("message")}')
        else:
            early.append(f'{summ["records"]} records')
        print(f'{tag} (start-up, {1e-9 * (t_kill - t_spawn):.2f} s after the spawn): {early[-1]}')
        if summ is not None and rc == 0 and (summ['corrupt_records'] or summ['gaps']):
            bad.append(f'{tag} (early): damaged log {summ}')
        continue
    if rc != 0 or summ is None:
        bad.append(f'{tag}: irbl-logconv exit {rc}: {stderr.strip()}')
        continue
    _, frames, slots_bad, tail = flight_log_file.read(path)
    n = len(frames)
    if n == 0:
        bad.append(f'{tag}: no record in the log')
        continue
    if slots_bad:
        bad.append(f'{tag}: {slots_bad} damaged frames')
    if summ['records'] != n or summ['torn_tail_bytes'] != tail or summ['corrupt_records'] != 0 or summ['gaps']:
        bad.append(f'{tag}: irbl-logconv says {summ}, the independent reader {n} frames, tail {tail}')
    if [f[0] for f in frames] != list(range(n)):
        bad.append(f'{tag}: writer sequence numbers not 0..{n - 1}')
    if summ['last_seq'] != n - 1:
        bad.append(f'{tag}: last seq {summ["last_seq"]}, expected {n - 1}')
    counts = {}
    for f in frames:
        prod = PRODUCERS.get(f[2], f'kind {f[2]}')
        want = counts.get(prod, 0)
        if f[3] != want:
            bad.append(f'{tag}: {prod} record {f[3]} where {want} was next (a record lost in the middle)')
            break
        counts[prod] = want + 1
    if tail >= flight_log_file.FRAME:
        bad.append(f'{tag}: tail of {tail} bytes')
    first = frames[0][1]
    newest = max(f[1] for f in frames)
    if summ['max_stamp_ns'] != newest:
        bad.append(f'{tag}: newest stamp {summ["max_stamp_ns"]} from irbl-logconv, {newest} from the file')
    if first < t_spawn:
        bad.append(f'{tag}: first record stamped before the spawn: not CLOCK_MONOTONIC')
    if newest > t_kill + 5_000_000:
        bad.append(f'{tag}: a record stamped {1e-6 * (newest - t_kill):.1f} ms after the kill: not the same clock')
    loss_ms = 1e-6 * (t_kill - newest)
    losses.append(loss_ms)
    recovered.append(n)
    torn_sizes.append(tail)
    print(f'{tag}: flew {1e-9 * (t_kill - first):.2f} s, {n} records ({", ".join(f"{v} {p}" for p, v in counts.items())}), '
          f'torn tail {tail} bytes, newest record {loss_ms:.1f} ms before the kill')
    if loss_ms > args.max_loss_ms:
        bad.append(f'{tag}: the newest record is {loss_ms:.1f} ms older than the kill (bound {args.max_loss_ms} ms)')

if losses:
    torn = [t for t in torn_sizes if t > 0]
    print(f'{len(losses)} kills in flight: loss worst {max(losses):.1f} ms, median {statistics.median(losses):.1f} ms; '
          f'records recovered {min(recovered)}-{max(recovered)} per log ({sum(recovered)} in all); torn tails '
          f'{len(torn)} of {len(torn_sizes)}' + (f' ({min(torn)}-{max(torn)} bytes)' if torn else ''))
if early:
    print(f'{len(early)} kills in the start-up: {", ".join(early)}')
for b in bad:
    print('FAIL:', b)
sys.exit(1 if bad else 0)
