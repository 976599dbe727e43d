#!/usr/bin/python3
"""Runs a case on one rank and on NP ranks (mpirun) and checks that they give the same answer (issue 16).

Usage: run_same_answer.py MPIEXEC SWSPH CASE OUT NP [--drop-table NAME]... [--append FILE]... [--set k=v]...
                          [--second-set k=v]... [--expect-rebalances THRESHOLD] [--expect-halo-extensions yes]
                          [--expect-halo-kept yes] [--expect-migrated-rows-at-most N]
                          [--expect-halo-kept-steps-at-least K]

With NP = 1 the second run is a plain one-rank run too, with the --second-set overrides (e.g. another cell-sort
policy: the answer must not depend on the store's order either).

CASE is copied into OUT with the data files beside it (without the tables named by --drop-table, e.g. splitting, which a distributed run
refuses) and with the text of each --append FILE after it (e.g. a [merging] table), then run with --particles-csv on one rank (plain swsph) and on NP ranks. Compared:
  * every particles_NNNN.csv: the same frames, and the same rows to the last digit once sorted by particle_id
    (the CSV holds the shortest text that reads back as each stored value: equal text is equal bits);
  * mass_balance.csv byte for byte (the total mass is summed in id order on any rank count);
  * gauges.csv to 1e-12 of each column's largest magnitude, a gauge's two velocity components the larger of
    theirs (a gauge's Shepard sum runs over the particles in store order, which differs between the runs:
    round-off only);
  * metrics.json, every value but wall_seconds, to 1e-9 (it is written with 10 significant digits).
With --expect-rebalances THRESHOLD the NP-rank run must also have rebalanced (run_summary.json: rebalances > 0)
and every rebalance must have left an imbalance at most THRESHOLD (max_imbalance_after_rebalance).
With --expect-halo-extensions yes the NP-rank run's depth solve must have widened the halo within a step at
least once (run_summary.json: halo_extensions > 0; engine::extend_halo), so that the same answer covers that path.
With --expect-halo-kept yes the NP-rank run must have sent a kept halo again in some steps and chosen its rows
again in others after the first (run_summary.json: halo_kept_steps > 0, halo_rebuilds > 1; mpi.halo_margin), so that
the same answer covers both.
With --expect-migrated-rows-at-most N the NP-rank run must have sent at most N rows to another owner over the run
(run_summary.json: migrated_rows, summed over the ranks), and with --expect-halo-kept-steps-at-least K have sent
its kept halo again in at least K builds (halo_kept_steps).
Exit 0 when all agree, 1 with the first difference otherwise.
"""
import csv
import json
import os
import re
import shutil
import subprocess
import sys


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def strip_tables(text, names):
    """The case text without the tables [name] / [[name]] / [name.*] of `names`."""
    out, skip = [], False
    for line in text.splitlines(keepends=True):
        m = re.match(r"\s*\[\[?\s*([A-Za-z0-9_.]+)\s*\]\]?", line)
        if m:
            skip = m.group(1).split(".")[0] in names
        if not skip:
            out.append(line)
    return "".join(out)


def run(cmd, log):
    print("$ " + " ".join(cmd), flush=True)
    with open(log, "w") as f:
        rc = subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT)
    if rc != 0:
        with open(log) as f:
            print(f.read()[-4000:])
        fail("exit status %d: %s" % (rc, " ".join(cmd)))


def rows_by_id(path):
    with open(path) as f:
        r = list(csv.reader(f))
    header, body = r[0], r[1:]
    if "particle_id" not in header:
        fail(path + ": no particle_id column")
    k = header.index("particle_id")
    return header, sorted(body, key=lambda row: int(row[k]))


def close_tables(a, b, what):
    with open(a) as f:
        ra = list(csv.reader(f))
    with open(b) as f:
        rb = list(csv.reader(f))
    if ra[0] != rb[0] or len(ra) != len(rb):
        fail("%s: header or row count differs (%d vs %d rows)" % (what, len(ra), len(rb)))
    cols = len(ra[0])
    scale = [max(abs(float(r[c])) for r in ra[1:] + rb[1:]) or 1.0 for c in range(cols)]
    # A velocity component's round-off follows the speed: the components NAME_u and NAME_v of a gauge share the
    # larger scale (in a 1-D channel the cross velocity v cancels to ~1e-17, a scale of round-off alone).
    for c, name in enumerate(ra[0]):
        if name.endswith("_u") and name[:-2] + "_v" in ra[0]:
            k = ra[0].index(name[:-2] + "_v")
            scale[c] = scale[k] = max(scale[c], scale[k])
    for ia, (x, y) in enumerate(zip(ra[1:], rb[1:])):
        for c in range(cols):
            if abs(float(x[c]) - float(y[c])) > 1e-12 * scale[c]:
                fail("%s row %d column %s: %s vs %s" % (what, ia + 1, ra[0][c], x[c], y[c]))


def prepare_case(case, out, drop=(), extra=()):
    """A fresh directory `out` holding CASE as case.toml (without the tables `drop`, with the texts `extra`
    after it) and the data files beside it; returns the path of case.toml."""
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    with open(case) as f:
        text = strip_tables(f.read(), drop)
    for e in extra:
        text += "\n" + e
    for f in os.listdir(os.path.dirname(os.path.abspath(case))):  # data files the case names (relative paths)
        src = os.path.join(os.path.dirname(os.path.abspath(case)), f)
        if os.path.isfile(src) and not f.endswith(".toml"):
            shutil.copy(src, out)
    local_case = os.path.join(out, "case.toml")
    with open(local_case, "w") as f:
        f.write(text)
    return local_case


def compare_runs(one, many, skip_metrics=("wall_seconds",)):
    """Checks that the output directories `one` and `many` hold the same answer (see the module comment);
    returns (frames, particles in the last frame)."""
    frames = sorted(f for f in os.listdir(one) if f.startswith("particles_") and f.endswith(".csv"))
    if not frames:
        fail("no particle frames in " + one)
    if frames != sorted(f for f in os.listdir(many) if f.startswith("particles_") and f.endswith(".csv")):
        fail("the runs wrote different frames")
    for fr in frames:
        ha, a = rows_by_id(os.path.join(one, fr))
        hb, b = rows_by_id(os.path.join(many, fr))
        if ha != hb:
            fail(fr + ": headers differ")
        if len(a) != len(b):
            fail("%s: %d vs %d particles" % (fr, len(a), len(b)))
        for x, y in zip(a, b):
            if x != y:
                diff = [ha[c] for c in range(len(x)) if x[c] != y[c]]
                fail("%s: particle %s differs in %s" % (fr, x[ha.index("particle_id")], ", ".join(diff)))
    with open(os.path.join(one, "mass_balance.csv")) as f1, open(os.path.join(many, "mass_balance.csv")) as f2:
        if f1.read() != f2.read():
            fail("mass_balance.csv differs")
    if os.path.exists(os.path.join(one, "gauges.csv")):
        close_tables(os.path.join(one, "gauges.csv"), os.path.join(many, "gauges.csv"), "gauges.csv")
    with open(os.path.join(one, "metrics.json")) as f1, open(os.path.join(many, "metrics.json")) as f2:
        m1, m2 = json.load(f1), json.load(f2)
    if sorted(m1) != sorted(m2):
        fail("metrics.json: different keys")
    for key in m1:
        if key in skip_metrics or m1[key] is None or m2[key] is None:
            continue
        # metrics.json holds 10 significant digits: round-off can move the last one
        if abs(m1[key] - m2[key]) > 1e-9 * max(abs(m1[key]), abs(m2[key]), 1e-300):
            fail("metrics.json %s: %r vs %r" % (key, m1[key], m2[key]))
    return len(frames), len(a)


def parse_case_options(args, k, more_options=()):
    """Reads the options from args[k] on, each with one value: --drop-table TABLE, --append FILE (its text),
    --set KEY=VALUE, and those named in more_options. Returns (tables to drop, the --set arguments for swsph,
    the appended texts, {option: [values]} for more_options)."""
    drop, sets, extra, more = [], [], [], {o: [] for o in more_options}
    while k < len(args):
        if k + 1 >= len(args):
            fail("option " + args[k] + " has no value")
        opt, value = args[k], args[k + 1]
        if opt == "--drop-table":
            drop.append(value)
        elif opt == "--append":
            with open(value) as f:
                extra.append(f.read())
        elif opt == "--set":
            sets += ["--set", value]
        elif opt in more:
            more[opt].append(value)
        else:
            fail("unknown argument " + opt)
        k += 2
    return drop, sets, extra, more


def main():
    args = sys.argv[1:]
    mpiexec, swsph, case, out, np_ = args[:5]
    drop, sets, extra, more = parse_case_options(args, 5, ("--second-set", "--expect-rebalances",
                                                           "--expect-halo-extensions", "--expect-halo-kept",
                                                           "--expect-migrated-rows-at-most",
                                                           "--expect-halo-kept-steps-at-least"))
    second = [a for v in more["--second-set"] for a in ("--set", v)]
    expect_rebalances = float(more["--expect-rebalances"][-1]) if more["--expect-rebalances"] else None
    local_case = prepare_case(case, out, drop, extra)
    one, many = os.path.join(out, "np1"), os.path.join(out, "np" + np_ + ("_second" if np_ == "1" else ""))
    common = ["run", local_case, "--particles-csv", "--threads", "1", "--quiet"] + sets
    run([swsph] + common + ["--out", one], os.path.join(out, "np1.log"))
    if np_ == "1":
        run([swsph] + common + second + ["--out", many], os.path.join(out, "second.log"))
    else:
        run([mpiexec, "-np", np_, "--oversubscribe", swsph] + common + second + ["--out", many],
            os.path.join(out, "np.log"))
    frames, particles = compare_runs(one, many)
    rebalanced = ""
    if expect_rebalances is not None:
        with open(os.path.join(many, "run_summary.json")) as f:
            summary = json.load(f)
        if summary.get("rebalances", 0) < 1:
            fail("no rebalance on %s ranks (run_summary.json: %r)" % (np_, summary.get("rebalances")))
        if summary["max_imbalance_after_rebalance"] > expect_rebalances:
            fail("a rebalance left an imbalance of %g > %g" % (summary["max_imbalance_after_rebalance"],
                                                             expect_rebalances))
        rebalanced = ", %d rebalances (largest imbalance %.3f, at most %.3f after one)" % (
            summary["rebalances"], summary["max_imbalance"], summary["max_imbalance_after_rebalance"])
    if more["--expect-halo-extensions"]:
        with open(os.path.join(many, "run_summary.json")) as f:
            extensions = json.load(f).get("halo_extensions", 0)
        if extensions < 1:
            fail("the halo was never extended within a step on %s ranks (run_summary.json: halo_extensions %r)"
                 % (np_, extensions))
        rebalanced += ", %d halo extensions" % extensions
    if more["--expect-halo-kept"]:
        with open(os.path.join(many, "run_summary.json")) as f:
            summary = json.load(f)
        kept, rebuilt = summary.get("halo_kept_steps", 0), summary.get("halo_rebuilds", 0)
        if kept < 1 or rebuilt < 2:
            fail("the halo was not both kept and chosen again on %s ranks (run_summary.json: halo_kept_steps %r, "
                 "halo_rebuilds %r)" % (np_, kept, rebuilt))
        rebalanced += ", halo kept in %d builds, chosen in %d" % (kept, rebuilt)
    if more["--expect-migrated-rows-at-most"]:
        limit = int(more["--expect-migrated-rows-at-most"][-1])
        with open(os.path.join(many, "run_summary.json")) as f:
            migrated = json.load(f).get("migrated_rows")
        if migrated is None or migrated > limit:
            fail("%r rows migrated on %s ranks, more than %d (run_summary.json: migrated_rows)" % (migrated, np_, limit))
        rebalanced += ", %d rows migrated" % migrated
    if more["--expect-halo-kept-steps-at-least"]:
        least = int(more["--expect-halo-kept-steps-at-least"][-1])
        with open(os.path.join(many, "run_summary.json")) as f:
            kept = json.load(f).get("halo_kept_steps", 0)
        if kept < least:
            fail("the halo was kept in %d builds on %s ranks, fewer than %d (run_summary.json: halo_kept_steps)"
                 % (kept, np_, least))
        rebalanced += ", halo kept in %d builds" % kept
    print("same answer on 1 and %s ranks%s: %d frames of %d particles bit for bit, mass balance byte for byte"
          % (np_, " (" + " ".join(second[1::2]) + ")" if second else "", frames, particles) + rebalanced)


if __name__ == "__main__":
    main()
