#!/usr/bin/env python3
"""Keeps docs/reliability.md's table of bad inputs true: runs every row's command and checks that
icvk exits with an error (1 to 127: no crash, no signal) and prints the row's message.

Usage: reliability_table.py ICVK REPO_ROOT WORKDIR

The table sits between the markers <!-- bad-inputs:begin --> and <!-- bad-inputs:end -->; each
row is | `ARGS` | `MESSAGE` |, ARGS the words after `icvk` (run from the repository root; $OUT is a
fresh directory for outputs), MESSAGE a text stderr must contain. Rows run with no Vulkan driver
(VK_DRIVER_FILES=/nonexistent/icd.json): each of these inputs must be refused before any GPU use.
"""
import os
import re
import shlex
import shutil
import subprocess
import sys

exe, root, work = sys.argv[1], sys.argv[2], sys.argv[3]
doc = open(os.path.join(root, "docs", "reliability.md"), encoding="utf-8").read()
m = re.search(r"<!-- bad-inputs:begin -->(.*?)<!-- bad-inputs:end -->", doc, re.S)
if not m:
    sys.exit("docs/reliability.md: no bad-inputs table markers")
rows = re.findall(r"^\|\s*`([^`]*)`\s*\|\s*`([^`]*)`\s*\|", m.group(1), re.M)
if len(rows) < 10:
    sys.exit(f"docs/reliability.md: only {len(rows)} rows in the bad-inputs table")

env = dict(os.environ, VK_DRIVER_FILES="/nonexistent/icd.json", ICVK_PROGRESS="off")
failures = 0
for i, (args, message) in enumerate(rows):
    out = os.path.join(work, f"row{i}")
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    argv = [exe] + [a.replace("$OUT", out) for a in shlex.split(args)]
    p = subprocess.run(argv, cwd=root, env=env, capture_output=True, text=True, timeout=120)
    ok = 1 <= p.returncode <= 127 and message in p.stderr
    left = os.listdir(out)
    if left:
        ok = False
    print(f"{'ok  ' if ok else 'FAIL'} icvk {args}  ->  rc {p.returncode}")
    if not ok:
        failures += 1
        print(f"     expected: {message}\n     stderr:   {p.stderr.strip()}\n     left in $OUT: {left}")
print(f"{len(rows) - failures} of {len(rows)} rows hold")
sys.exit(1 if failures else 0)
