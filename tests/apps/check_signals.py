#!/usr/bin/python3
"""Proves that SIGTERM (what batch schedulers send at a job's time limit) and SIGINT stop `swsph run` cleanly:
while stepping, with exit 143 / 130, a checkpoint that restarts, metrics.json and run_summary.json with
"completed": false and a progress.json saying interrupted with that exit status; during set-up, with the same
exit status and a run_summary.json saying so.
Usage: check_signals.py SWSPH CASES_DIR OUT_DIR"""
import glob
import json
import os
import shutil
import signal
import subprocess
import sys
import time

exe, cases, out = sys.argv[1:4]
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


def run_and_signal(args, marker, sig, delay=0.0):
    """Starts `swsph run ARGS`, waits for a log line containing `marker`, sends `sig` after `delay` s; returns
    (exit status, whole output)."""
    p = subprocess.Popen([exe, "run", *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    seen, lines = False, []
    deadline = time.time() + 120
    for line in p.stdout:
        lines.append(line)
        if not seen and marker in line:
            seen = True
            time.sleep(delay)
            p.send_signal(sig)
        if time.time() > deadline:
            p.kill()
            break
    rc = p.wait(timeout=120)
    return rc, "".join(lines)


def summary(d):
    with open(os.path.join(d, "run_summary.json")) as f:
        return json.load(f)


dbdb = os.path.join(cases, "dbdb", "case.toml")
for sig, code in ((signal.SIGTERM, 143), (signal.SIGINT, 130)):
    name = signal.Signals(sig).name
    d = os.path.join(out, "stepping_" + name)
    shutil.rmtree(d, ignore_errors=True)
    rc, log = run_and_signal([dbdb, "--out", d, "--threads", "1", "--quiet"], "resolved schedule", sig, 0.5)
    check(rc == code, f"{name} while stepping: exit {rc}, expected {code}")
    check(f"interrupted by {name}" in log, f"{name} while stepping: the log names the signal")
    ckpts = glob.glob(os.path.join(d, "checkpoint_step*.bin"))
    check(len(ckpts) == 1 and os.path.exists(os.path.join(d, "checkpoint_latest.bin")),
          f"{name} while stepping: checkpoint_stepNNNNNN.bin and checkpoint_latest.bin written")
    check(os.path.exists(os.path.join(d, "metrics.json")), f"{name} while stepping: metrics.json written")
    check(not summary(d)["completed"], f"{name} while stepping: run_summary.json says completed false")
    check(not glob.glob(os.path.join(d, "*.tmp")), f"{name} while stepping: no .tmp file left")
    pj = os.path.join(d, "progress.json")
    prog = json.load(open(pj)) if os.path.exists(pj) else {}
    check(prog.get("state") == "interrupted" and prog.get("exit_status") == code,
          f"{name} while stepping: progress.json says interrupted with exit status {code} (got {prog.get('state')}, "
          f"{prog.get('exit_status')})")
    if sig == signal.SIGTERM and ckpts:
        # The checkpoint restarts (stopped again once it runs).
        rc2, log2 = run_and_signal(["--restart", ckpts[0], "--out", d + "_restart", "--threads", "1", "--quiet"],
                                   "resolved schedule", sig, 0.2)
        check(rc2 == code and "restarted from" in log2, f"restart from the {name} checkpoint: exit {rc2}")

# During set-up: a fine bed lattice (about 8e5 bed particles) keeps the set-up busy for a while.
d = os.path.join(out, "setup_SIGTERM")
shutil.rmtree(d, ignore_errors=True)
rc, log = run_and_signal([dbdb, "--out", d, "--threads", "1", "--quiet", "--set", "bed.spacing=0.002"],
                         "setting up", signal.SIGTERM)
check(rc == 143, f"SIGTERM during set-up: exit {rc}, expected 143")
check("interrupted during set-up" in log, "SIGTERM during set-up: the log says so")
s = summary(d) if os.path.exists(os.path.join(d, "run_summary.json")) else {}
check(s.get("completed") is False and s.get("stopped_in") == "set-up",
      "SIGTERM during set-up: run_summary.json says completed false, stopped in set-up")
if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
