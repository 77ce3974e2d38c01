#!/usr/bin/env python3
"""Runs every shell command of README.md's code blocks against a build, so the README cannot drift
from the binaries. Each command runs as written in a scratch directory that mirrors the source tree
(relative paths like deploy/flight.toml resolve; outputs like build/sim/run land in the scratch),
with irbl-* taken from --bin. Optional [..] groups are dropped, and `...` stands for the arguments
of the last command written in full with the same words before it. What cannot run here (hardware, root, a network
device, ROS, hours of runs) is in RULES, each with its reason and a cheaper check:
  dry   make -n TARGET in the source tree (the target exists and its recipe expands);
  list  the command with --list appended (the arguments parse; the runs are printed, not run);
  help  PROGRAM --help exits 0, and every --option of the command is in that help.
A command checks its outputs too: --out DIR of `irbl-sim run|demo` holds metrics.json, and a
--timing-report file is JSON. Exit 0 when every command passed; 1 with the failures listed.

  readme_commands.py --bin BUILD/bin --source SRC --work DIR [--readme FILE] [--only REGEX]
"""
import argparse
import json
import os
import re
import shlex
import shutil
import subprocess
import sys

MAX_README_LINES = 200

# (regex on the command as written, mode, reason). Every rule must match a README command.
RULES = [
    (r'^make (demo|test)$', 'dry',
     'installs Debian packages as root and builds whole presets (make test: hours on 2 cores)'),
    (r'^irbl-sim table --paper 1\.\.4 ', 'list', 'Tables 1-4 x 10 repeats: hundreds of runs (hours)'),
    (r'^irbl-sim table --scale ', 'list', 'the scale sweep: up to 50 robots x 80 runs (hours)'),
    (r'^irbl-sim ablate ', 'list', 'every row of Table 2 flown twice over 10 seeds (hours)'),
    (r'^irbl-flight --hal replay --rosbag ', 'help-ros', 'needs a ROS 1 build and a recorded bag (docs/ros.md)'),
    (r'^irbl-flight --hal linux ', 'help', 'needs the MID-360, the DroneCAN ESC bus (SocketCAN) and the odometry link'),
    (r'^irbl-flight --preflight ', 'help',
     'checks the flight computer itself: /etc/irbl, network and CAN devices, RT privileges'),
]


def readme_commands(text):
    """The commands of the ```sh blocks: continuations joined, comments and blank lines dropped."""
    cmds, block, pending = [], None, ''
    for line in text.splitlines():
        if line.startswith('```'):
            block = None if block is not None else line[3:].strip()
            continue
        if block not in ('sh', 'bash', 'shell', 'console'):
            continue
        line = pending + line.strip()
        if line.endswith('\\'):
            pending = line[:-1] + ' '
            continue
        pending = ''
        line = re.sub(r'(^|\s)#.*$', '', line).strip()
        if line:
            cmds.append(line)
    return cmds


def drop_optional(words):
    """Removes [..] groups (they may span several words)."""
    out, depth = [], 0
    for w in words:
        if depth == 0 and w.startswith('['):
            depth = 1
            w = w[1:]
        if depth:
            depth += w.count('[') - w.count(']')
            continue
        out.append(w)
    return out


def expand(words, earlier):
    """`...` -> the arguments of the last earlier command written in full (without `...`) that
    starts with the same words."""
    if '...' not in words:
        return words
    i = words.index('...')
    prefix = words[:i]
    for prev in reversed(earlier):
        if prev[:i] == prefix and '...' not in prev:
            return prefix + prev[i:] + words[i + 1:]
    raise ValueError(f"no earlier command for '...' after {' '.join(prefix)}")


def option_names(words):
    return [w.split('=', 1)[0] for w in words if w.startswith('--')]


def run(argv, cwd, timeout):
    env = dict(os.environ, ASAN_OPTIONS=os.environ.get('ASAN_OPTIONS', 'detect_leaks=0'))
    try:
        p = subprocess.run(argv, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=env)
    except subprocess.TimeoutExpired:
        return None, '', f'timed out after {timeout} s'
    return p.returncode, p.stdout, p.stderr


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--bin', required=True, help='the build tree\'s bin/ folder')
    ap.add_argument('--source', required=True, help='the source tree (make -n runs there)')
    ap.add_argument('--work', required=True, help='scratch directory (emptied first)')
    ap.add_argument('--readme', help='default: SOURCE/README.md')
    ap.add_argument('--only', help='run only the commands matching this regex')
    ap.add_argument('--timeout', type=float, default=600, help='per command, seconds')
    args = ap.parse_args()
    src = os.path.abspath(args.source)
    readme = args.readme or os.path.join(src, 'README.md')
    text = open(readme, encoding='utf-8').read()
    bad = []
    if text.count('\n') > MAX_README_LINES:
        bad.append(f'{readme} has {text.count(chr(10))} lines (at most {MAX_README_LINES})')

    # Scratch mirror of the source tree, without its build trees.
    work = os.path.abspath(args.work)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    for entry in os.listdir(src):
        if entry not in ('build', '.git'):
            os.symlink(os.path.join(src, entry), os.path.join(work, entry))

    cmds = readme_commands(text)
    used_rules = set()
    earlier = []
    for cmd in cmds:
        rule = next(((i, mode, why) for i, (rx, mode, why) in enumerate(RULES) if re.search(rx, cmd)), None)
        if rule:
            used_rules.add(rule[0])
        written = drop_optional(shlex.split(cmd))
        earlier.append(written)
        if args.only and not re.search(args.only, cmd):
            continue
        try:
            words = expand(written, earlier[:-1])
        except ValueError as e:
            bad.append(f'{cmd}: {e}')
            continue
        prog, rest = words[0], words[1:]
        mode = rule[1] if rule else 'run'
        if prog == 'make':
            if mode != 'dry':
                bad.append(f'{cmd}: make commands need a dry rule (they install and build)')
                continue
            argv = ['make', '-n', '-C', src] + rest
        else:
            exe = os.path.join(os.path.abspath(args.bin), prog)
            if not os.access(exe, os.X_OK):
                bad.append(f'{cmd}: {exe} not built')
                continue
            argv = [exe, '--help'] if mode.startswith('help') else [exe] + rest + (['--list'] if mode == 'list' else [])
        label = f"[{mode}{' - ' + rule[2] if rule else ''}]"
        print(f'$ {cmd}\n  {label}: {" ".join(argv)}', flush=True)
        rc, out, err = run(argv, work, args.timeout)
        if rc != 0:
            tail = '\n    '.join((err or out).strip().splitlines()[-5:])
            bad.append(f'{cmd}: exit {rc}\n    {tail}')
            continue
        if mode == 'help':
            missing = [o for o in option_names(rest) if o not in out]
            if missing:
                bad.append(f'{cmd}: {prog} --help does not list {", ".join(missing)}')
        if mode == 'help-ros' and '--rosbag' in out:  # a ROS build: its options must be there
            missing = [o for o in option_names(rest) if o not in out]
            if missing:
                bad.append(f'{cmd}: {prog} --help does not list {", ".join(missing)}')
        if mode == 'list' and not out.strip():
            bad.append(f'{cmd}: --list printed no runs')
        if mode == 'run':
            if prog == 'irbl-sim' and rest[:1] in (['run'], ['demo']):
                out_dir = rest[rest.index('--out') + 1] if '--out' in rest else 'build/demo'
                if not os.path.isfile(os.path.join(work, out_dir, 'metrics.json')):
                    bad.append(f'{cmd}: no {out_dir}/metrics.json')
            if '--timing-report' in rest:
                report = os.path.join(work, rest[rest.index('--timing-report') + 1])
                try:
                    json.load(open(report))
                except (OSError, ValueError) as e:
                    bad.append(f'{cmd}: timing report: {e}')

    for i, (rx, _, _) in enumerate(RULES):
        if i not in used_rules and not args.readme and not args.only:
            bad.append(f'rule {rx!r} matches no README command: remove it')
    print(f'{len(cmds)} README commands')
    if bad:
        print('FAILED:\n  ' + '\n  '.join(bad))
        return 1
    print('every README command works')
    return 0


if __name__ == '__main__':
    sys.exit(main())
