#!/usr/bin/env python3
"""Kill and concurrency trials of evgrid's transactional outputs (issue 16).

For each of simulate, map, learn and export on the quick configuration of a two-view traverse
of the scene (the smallest that exercises every stage, so the trials stay cheap on 2 cores):
TRIALS runs killed
with SIGKILL at a random (seeded) moment, and TRIALS pairs of concurrent runs on the same
outputs. Each output is checked against two reference runs made first ("old", what was there
before, and "new", what the trial run makes): after every trial each output must be byte for
byte one of them (or absent where there was none), never anything else; after a last whole run
no staging (NAME.partial-*, NAME.old-*) may be left. Concurrent runs must both succeed.

Usage: transactional_outputs_trials.py --evgrid BIN --scene SCENE [--trials N] [--seed S]
Exit 0 when every trial holds; 1 with the failed trials listed.
"""
import argparse
import hashlib
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time


def digest(path):
    """sha256 of a file, or of a folder's relative paths and file contents; None if absent."""
    if not os.path.lexists(path):
        return None
    h = hashlib.sha256()
    if os.path.isfile(path):
        with open(path, "rb") as f:
            h.update(f.read())
        return h.hexdigest()
    for root, dirs, files in os.walk(path):
        dirs.sort()
        for name in sorted(files):
            full = os.path.join(root, name)
            h.update(os.path.relpath(full, path).encode() + b"\0")
            with open(full, "rb") as f:
                h.update(hashlib.sha256(f.read()).digest())
    return h.hexdigest()


def staging_debris(folder):
    return sorted(n for n in os.listdir(folder) if ".partial-" in n or ".old-" in n)


def place(reference, path):
    """Puts a copy of `reference` (file or folder) at `path`, replacing what is there."""
    if os.path.isdir(path) and not os.path.islink(path):
        shutil.rmtree(path)
    elif os.path.lexists(path):
        os.remove(path)
    if os.path.isdir(reference):
        shutil.copytree(reference, path)
    else:
        shutil.copy2(reference, path)


class Case:
    """One command: its outputs, the arguments of its old and new runs, and their results."""

    def __init__(self, name, work, outputs, old_args, new_args):
        self.name, self.work, self.outputs = name, work, outputs
        self.old_args, self.new_args = old_args, new_args
        self.old, self.new, self.refs = [], [], {}
        self.seconds = 0.0


def two_view_scene(scene, folder):
    """The scene with a traverse of 2 stops, 1 heading, beside a link to its assets."""
    with open(scene) as f:
        text = f.read()
    text, n1 = re.subn(r"(?m)^(\s+stops:)\s*\d+", r"\1 2", text)
    text, n2 = re.subn(r"(?m)^(\s+headings:)\s*\d+", r"\1 1", text)
    if n1 != 1 or n2 != 1:
        sys.exit("%s: no single traverse stops/headings to shrink" % scene)
    for name in os.listdir(os.path.dirname(scene)):
        if os.path.isdir(os.path.join(os.path.dirname(scene), name)):
            os.symlink(os.path.join(os.path.dirname(scene), name), os.path.join(folder, name))
    path = os.path.join(folder, "trials.scene")
    with open(path, "w") as f:
        f.write(text)
    return path


def run(evgrid, args, cwd):
    r = subprocess.run([evgrid] + args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        sys.exit("reference run failed: evgrid %s\n%s" % (" ".join(args), r.stdout.decode()))


def make_references(evgrid, case):
    """Runs old and new once each, keeps copies of their outputs, times the new run."""
    for which, args in (("old", case.old_args), ("new", case.new_args)):
        start = time.monotonic()
        run(evgrid, args, case.work)
        if which == "new":
            case.seconds = time.monotonic() - start
        for out in case.outputs:
            ref = os.path.join(case.work, "ref-%s-%s" % (which, os.path.basename(out)))
            place(os.path.join(case.work, out), ref)
            case.refs[(which, out)] = ref
        getattr(case, which).extend(digest(os.path.join(case.work, o)) for o in case.outputs)


def put_old(case):
    for out in case.outputs:
        place(case.refs[("old", out)], os.path.join(case.work, out))


def judge(case, label, failures, tally):
    """Each output must be whole: the old or the new reference, byte for byte. The tally says
    whether the outputs agree (all old, all new) or are "mixed" (each whole, from different
    runs: only a kill inside the final pass of renames can make that)."""
    possible = {"old", "new"}
    for i, out in enumerate(case.outputs):
        d = digest(os.path.join(case.work, out))
        matches = {w for w, ref in (("old", case.old[i]), ("new", case.new[i])) if d == ref}
        if not matches:
            failures.append("%s %s: %s is neither the old nor the new output (%s)" %
                            (case.name, label, out, "absent" if d is None else "changed"))
            return
        possible &= matches
    key = "mixed" if not possible else ("new" if "new" in possible else "old")
    tally[key] = tally.get(key, 0) + 1


def kill_trials(evgrid, case, trials, rng, failures):
    tally = {}
    for t in range(trials):
        put_old(case)
        proc = subprocess.Popen([evgrid] + case.new_args, cwd=case.work,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.0, 1.1 * case.seconds))
        proc.kill()
        proc.wait()
        judge(case, "kill trial %d" % t, failures, tally)
    return tally


def concurrent_pairs(evgrid, case, trials, failures):
    tally = {}
    for t in range(trials):
        put_old(case)
        a = subprocess.Popen([evgrid] + case.old_args, cwd=case.work, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT)
        b = subprocess.Popen([evgrid] + case.new_args, cwd=case.work, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT)
        for p, which in ((a, "old"), (b, "new")):
            text = p.communicate()[0].decode(errors="replace")
            if p.returncode != 0:
                failures.append("%s pair %d: the %s run failed (exit %d): %s" %
                                (case.name, t, which, p.returncode, text.strip()[-300:]))
        judge(case, "pair %d" % t, failures, tally)
        debris = staging_debris(case.work)
        if debris:
            failures.append("%s pair %d: staging left behind: %s" % (case.name, t, debris))
    return tally


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--evgrid", required=True)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--seed", type=int, default=16)
    ap.add_argument("--only", default="", help="comma-separated subset of the commands")
    args = ap.parse_args()
    evgrid, scene = os.path.abspath(args.evgrid), os.path.abspath(args.scene)
    rng = random.Random(args.seed)
    started = time.monotonic()
    root = tempfile.mkdtemp(prefix="evg-txn-")
    try:
        def folder(name):
            path = os.path.join(root, name)
            os.makedirs(path)
            return path

        # Shared inputs: the quick data set and two grids of it.
        inputs = folder("inputs")
        scene = two_view_scene(scene, inputs)
        run(evgrid, ["simulate", scene, "--quick", "--no-pictures", "--seed", "1", "--out", "ds"],
            inputs)
        ds = os.path.join(inputs, "ds")
        run(evgrid, ["map", ds, "--out", "few.evg", "--views", "0"], inputs)
        run(evgrid, ["map", ds, "--out", "all.evg"], inputs)
        sim = ["simulate", scene, "--quick", "--no-pictures", "--out", "ds"]
        learn = ["learn", ds, "--out", "m.json", "--stride", "4", "--no-overhead", "--params",
                 "occupied_weight"]
        cases = [
            Case("simulate", folder("simulate"), ["ds"], sim + ["--seed", "1"],
                 sim + ["--seed", "2"]),
            Case("map", folder("map"), ["m.evg", "m.model.json"],
                 ["map", ds, "--out", "m.evg", "--views", "0", "--save-model", "m.model.json"],
                 ["map", ds, "--out", "m.evg", "--save-model", "m.model.json"]),
            Case("learn", folder("learn"), ["m.json", "m.curve.png"],
                 learn + ["--max-evals", "1"], learn + ["--max-evals", "3"]),
            Case("export", folder("export"), ["x.ply", "x.bt"],
                 ["export", os.path.join(inputs, "few.evg"), "--ply", "x.ply", "--bt", "x.bt"],
                 ["export", os.path.join(inputs, "all.evg"), "--ply", "x.ply", "--bt", "x.bt"]),
        ]
        if args.only:
            cases = [c for c in cases if c.name in args.only.split(",")]
        failures = []
        for case in cases:
            make_references(evgrid, case)
            killed = kill_trials(evgrid, case, args.trials, rng, failures)
            paired = concurrent_pairs(evgrid, case, args.trials, failures)
            put_old(case)
            run(evgrid, case.new_args, case.work)  # a whole run after the trials cleans up
            judge(case, "final run", failures, {})
            debris = staging_debris(case.work)
            if debris:
                failures.append("%s: staging left after a whole run: %s" % (case.name, debris))
            print("%-8s run %.2f s; %d kills: %s; %d pairs: %s" %
                  (case.name, case.seconds, args.trials, killed, args.trials, paired), flush=True)
        print("%d commands, %d kills and %d pairs each: %.0f s" %
              (len(cases), args.trials, args.trials, time.monotonic() - started))
        for f in failures:
            print("FAIL " + f)
        return 1 if failures else 0
    finally:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
