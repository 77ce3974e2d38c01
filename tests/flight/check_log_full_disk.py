#!/usr/bin/env python3
"""Full disk under the flight log, without root: a SITL flight (`irbl-flight --hal sim --log F`)
runs under a file size limit (RLIMIT_FSIZE) that the log reaches after about a second, so every
later write fails (EFBIG, as ENOSPC would). Checks: the flight runs to its end and exits 0 (no
SIGXFSZ, no stall), its report counts the dropped records and names the error, no ring dropped a
record (the producers never waited for the disk), every task kept running, the vehicle stayed in
nominal mode, and the log holds exactly the records the report says were written, whole and
undamaged (read by irbl-logconv and by flight_log_file.py), filling the limit to the last frame.

usage: check_log_full_disk.py FLIGHT LOGCONV WORKDIR"""
import json
import os
import resource
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import flight_log_file  # noqa: E402

flight, logconv, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)
log, report = os.path.join(work, 'full_disk.bin'), os.path.join(work, 'full_disk_report.json')
for f in (log, report):
    if os.path.exists(f):
        os.remove(f)
LIMIT = 16 * 1024  # about 120 records (1.5 s of flight); the report (about 4 KiB) fits under it
DURATION = 6.0
bad = []


def limit_file_size():
    resource.setrlimit(resource.RLIMIT_FSIZE, (LIMIT, LIMIT))


p = subprocess.run([flight, '--hal', 'sim', '--scenario', 'forest', '--robots', '1', '--duration', str(DURATION),
                    '--log', log, '--timing-report', report], preexec_fn=limit_file_size, capture_output=True,
                   text=True, timeout=180)
print(p.stderr[-1500:])
if p.returncode != 0:
    sys.exit(f'FAIL: irbl-flight exited {p.returncode} under a full disk')
r = json.load(open(report))
print(f"report: log_records {r['log_records']}, log_disk_dropped {r['log_disk_dropped']}, log_dropped "
      f"{r['log_dropped']}, log_write_errors {r['log_write_errors']}, log_last_write_error "
      f"'{r['log_last_write_error']}', final mode {r['final_mode']}")
if r['log_disk_dropped'] < 100:
    bad.append(f"only {r['log_disk_dropped']} records dropped for the full disk")
if r['log_write_errors'] < 1 or r['log_last_write_error'] != os.strerror(27):  # EFBIG
    bad.append(f"write errors {r['log_write_errors']}, last '{r['log_last_write_error']}'")
if r['log_dropped'] != 0:
    bad.append(f"{r['log_dropped']} records dropped by full rings: the producers felt the disk")
if r['final_mode'] != 'nominal' or r['failsafe_events']:
    bad.append(f"final mode {r['final_mode']}, failsafe events {r['failsafe_events']}")
for t in r['tasks']:
    want = 0.5 * DURATION * 1e6 / t['period_us']
    if t['runs'] < want:
        bad.append(f"task {t['name']} ran {t['runs']} times, fewer than {want:.0f}")
if 'dropped (write failed: File too large)' not in p.stderr:
    bad.append('the end-of-flight line does not name the failed writes')

s = subprocess.run([logconv, log, '--summary'], capture_output=True, text=True, timeout=60)
summ = json.loads(s.stdout) if s.returncode == 0 else {}
_, frames, slots_bad, tail = flight_log_file.read(log)
size = os.path.getsize(log)
print(f'log: {size} bytes, {len(frames)} frames, irbl-logconv: {s.stderr.strip()}')
if s.returncode != 0 or summ.get('records') != r['log_records'] or len(frames) != r['log_records']:
    bad.append(f"log holds {len(frames)} frames (irbl-logconv {summ.get('records')}), report says {r['log_records']}")
if slots_bad or tail or summ.get('torn_tail_bytes') or summ.get('corrupt_records') or summ.get('gaps'):
    bad.append(f'damaged log: {slots_bad} bad frames, tail {tail}, {summ}')
if [f[0] for f in frames] != list(range(len(frames))):
    bad.append('writer sequence numbers not consecutive')
if not LIMIT - flight_log_file.FRAME < size <= LIMIT:
    bad.append(f'log of {size} bytes: the limit {LIMIT} was not filled to its last whole frame')
for b in bad:
    print('FAIL:', b)
sys.exit(1 if bad else 0)
