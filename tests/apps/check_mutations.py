#!/usr/bin/python3
"""Mutation test of the case reader and set-up: mutates the bundled cases (cases/*/case.toml) with a fixed seed
(delete a key or a table, a value of the wrong type, zero, negative, huge, NaN or infinite, truncation, a
duplicated table) and runs each mutant briefly. Every mutant must either be rejected with exit 2 and a message
naming the mutant file, or run to a designed end (0, 3 for an invalid state, 4 for lost water) within the time bound: never a
signal, an internal error (exit 1), a bad_alloc, or a hang.
Usage: check_mutations.py SWSPH CASES_DIR OUT_DIR [MUTANTS [SEED]]"""
import os
import random
import re
import shutil
import subprocess
import sys
import time

exe, cases, out = sys.argv[1:4]
count = int(sys.argv[4]) if len(sys.argv) > 4 else 40
seed = int(sys.argv[5]) if len(sys.argv) > 5 else 17
time_bound = 60  # seconds per mutant; a brief run takes well under one
rng = random.Random(seed)
ok_status = {0: "ran", 2: "rejected", 3: "invalid state", 4: "lost water"}


def entries(text):
    """(kind, first line, last line, name) of each table header and key (multi-line arrays included)."""
    lines = text.split("\n")
    out, k = [], 0
    while k < len(lines):
        s = lines[k].split("#", 1)[0].strip()
        if s.startswith("["):
            out.append(("table", k, k, s))
        elif "=" in s:
            j = k
            depth = s.count("[") - s.count("]")
            while depth > 0 and j + 1 < len(lines):
                j += 1
                t = lines[j].split("#", 1)[0]
                depth += t.count("[") - t.count("]")
            out.append(("key", k, j, s.split("=", 1)[0].strip()))
            k = j
        k += 1
    return lines, out


def table_span(lines, ents, idx):
    """Lines of the table whose header is ents[idx] (up to the next header)."""
    start = ents[idx][1]
    end = len(lines)
    for e in ents[idx + 1:]:
        if e[0] == "table":
            end = e[1]
            break
    return start, end


NUMBER = re.compile(r"(?<![\w.])[-+]?(\d+\.?\d*([eE][-+]?\d+)?|\.\d+)")


def mutate(text):
    """One mutant: (description, text)."""
    lines, ents = entries(text)
    keys = [e for e in ents if e[0] == "key"]
    tables = [i for i, e in enumerate(ents) if e[0] == "table"]
    op = rng.choice(["delete_key", "delete_table", "wrong_type", "zero", "negative", "huge", "tiny", "nan", "inf",
                     "truncate", "duplicate_table", "empty_array"])
    if op == "truncate":
        n = rng.randrange(len(text))
        return f"truncated at byte {n}", text[:n]
    if op in ("delete_table", "duplicate_table"):
        idx = rng.choice(tables)
        a, b = table_span(lines, ents, idx)
        block = lines[a:b]
        if op == "delete_table":
            return f"deleted table {ents[idx][3]}", "\n".join(lines[:a] + lines[b:])
        return f"duplicated table {ents[idx][3]}", "\n".join(lines[:b] + block + lines[b:])
    kind, a, b, name = rng.choice(keys)
    if op == "delete_key":
        return f"deleted key {name} (line {a + 1})", "\n".join(lines[:a] + lines[b + 1:])
    head, value = lines[a].split("=", 1)
    body = "\n".join([value] + lines[a + 1:b + 1])
    if op == "wrong_type":
        new = ' "mutant"' if not body.strip().startswith('"') else " 7"
        if body.strip().startswith("[") and rng.random() < 0.5:
            new = " 1.5"
    elif op == "empty_array":
        new = " []"
    else:
        repl = {"zero": "0", "negative": None, "huge": "1e300", "tiny": "1e-300", "nan": "nan", "inf": "inf"}[op]
        m = NUMBER.search(body)
        if not m:
            new = ' "' + op + '"'  # a string where a number was wanted is a wrong type too
        else:
            num = m.group(0)
            r = repl if repl is not None else (num[1:] if num.startswith("-") else "-" + num.lstrip("+"))
            new = body[:m.start()] + r + body[m.end():]
            new = new if new.startswith(" ") else " " + new
    return f"{op} of {name} (line {a + 1})", "\n".join(lines[:a] + [head + "=" + new] + lines[b + 1:])


sources = sorted(os.path.join(cases, d, "case.toml") for d in os.listdir(cases)
                 if os.path.exists(os.path.join(cases, d, "case.toml")))
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
# Copies of the case folders, so data files named relative to a case (series, measured gauges) still resolve.
for s in sources:
    shutil.copytree(os.path.dirname(s), os.path.join(out, os.path.basename(os.path.dirname(s))))
failures, tally = [], {}
t0 = time.time()
for k in range(count):
    src = sources[k % len(sources)]
    with open(src) as f:
        what, text = mutate(f.read())
    name = os.path.basename(os.path.dirname(src))
    path = os.path.join(out, name, f"mutant_{k:04d}.toml")
    with open(path, "w") as f:
        f.write(text)
    cmd = [exe, "run", path, "--out", os.path.join(out, "runs", f"{k:04d}"), "--threads", "1", "--quiet",
           "--set", "time.end=0.01"]
    start = time.time()
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=time_bound)
        rc, log = p.returncode, p.stdout
    except subprocess.TimeoutExpired as e:
        rc, log = "timeout", (e.stdout or b"").decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
    took = time.time() - start
    bad = None
    if rc not in ok_status:
        bad = f"exit {rc}"
    elif "bad_alloc" in log or "internal error" in log:
        bad = "internal error in the output"
    elif rc == 2 and os.path.basename(path) not in log:
        bad = "rejected without naming the file"
    tally[ok_status.get(rc, "failed")] = tally.get(ok_status.get(rc, "failed"), 0) + 1
    if bad:
        failures.append(f"{path} ({what}): {bad}; {took:.1f} s\n{log[-2000:]}")
    print(f"{'FAIL' if bad else 'ok  '} {k:4d} {name:22s} {what:50s} -> {ok_status.get(rc, rc)} ({took:.1f} s)",
          flush=True)
print(f"{count} mutants in {time.time() - t0:.0f} s: " + ", ".join(f"{v} {k}" for k, v in sorted(tally.items())))
for f in failures:
    print("FAIL", f)
sys.exit(1 if failures else 0)
