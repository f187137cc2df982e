#!/usr/bin/env python3
"""sphbim-mpi run for real under mpirun (3 ranks, oversubscribed), against `sphbim sweep`.

Usage: mpi_sweep_test.py SPHBIM SPHBIM_MPI CASE   (CTest runs one case per test)

Each case runs in a temporary folder and exits 1 with a message on the first difference.
Timing columns are the only ones allowed to differ from the serial run: every key ending in
"seconds", and the cache's reuse flags (cost.fluid_reused, cost.boundary_reused: whether the
process that computed a point had the term in its cache, which depends on how the points were
shared out); the database's computed_at, finished_at and worker are not compared.
"""

import csv
import fcntl
import json
import os
import pathlib
import sqlite3
import subprocess
import sys
import tempfile

SPHBIM, SPHBIM_MPI, CASE = sys.argv[1:4]
MPIRUN = ["mpirun", "--oversubscribe", "-n", "3"]
# Every run ends by itself: a rank left waiting would be a hang, which this turns into a failure.
TIMEOUT = 120

# 48 points, the costly ones (R/dx = 24) among cheap ones.
SPEC = {"axes": [{"key": "particles.R_over_dx", "list": [2, 24, 3, 4, 6, 8]},
                 {"key": "faces.R_over_dl", "linspace": {"start": 2, "stop": 9, "count": 8}}]}
POINTS = 48
# 48 points of one cost (each sum timed over 20 ms): the killed runs' batches are predictable.
UNIFORM = {"base": {"particles": {"R_over_dx": 6}},
           "axes": [{"key": "faces.R_over_dl", "linspace": {"start": 2, "stop": 9, "count": 48}}]}


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)


def run(args, env=None, expect=None):
    full_env = dict(os.environ, **(env or {}))
    p = subprocess.run(args, capture_output=True, text=True, timeout=TIMEOUT, env=full_env)
    if expect is not None:
        check(p.returncode == expect,
              f"{' '.join(args)}: exit {p.returncode}, expected {expect}\n{p.stderr}")
    return p


def mpi(args, env=None, expect=None, ranks=3):
    return run(["mpirun", "--oversubscribe", "-n", str(ranks), SPHBIM_MPI] + args, env, expect)


def untimed(value):
    if isinstance(value, dict):
        return {k: untimed(v) for k, v in value.items()
                if not k.endswith("seconds") and not k.endswith("_reused")}
    if isinstance(value, list):
        return [untimed(v) for v in value]
    return value


def csv_untimed(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    keep = [i for i, name in enumerate(rows[0])
            if not name.endswith("seconds") and not name.endswith("_reused")]
    return [[row[i] for i in keep] for row in rows]


def db_rows(path):
    """The sweep's points and results, without timing, in index order."""
    with sqlite3.connect(path) as db:
        sweeps = db.execute("SELECT spec, total FROM sweeps").fetchall()
        points = db.execute(
            "SELECT p.idx, p.hash, p.parameters, p.state, p.reason, r.result FROM points p"
            " LEFT JOIN results r ON r.hash = p.hash ORDER BY p.idx").fetchall()
    return sweeps, [(i, h, par, st, re, untimed(json.loads(res)) if res else None)
                    for i, h, par, st, re, res in points]


def done_count(path):
    with sqlite3.connect(path) as db:
        check(db.execute("PRAGMA integrity_check").fetchone()[0] == "ok", f"{path} is damaged")
        return db.execute("SELECT count(*) FROM points WHERE state = 'done'").fetchone()[0]


def write_spec(d, spec=SPEC, name="spec.json"):
    path = d / name
    path.write_text(json.dumps(spec))
    return str(path)


def identical(d, extension):
    spec = write_spec(d)
    serial, parallel = str(d / f"serial.{extension}"), str(d / f"mpi.{extension}")
    run([SPHBIM, "sweep", spec, "--out", serial], expect=0)
    p = mpi(["sweep", spec, "--out", parallel], expect=0)
    check(f"{POINTS} points computed on 2 workers" in p.stderr, p.stderr)
    if extension == "csv":
        a, b = csv_untimed(serial), csv_untimed(parallel)
        check(len(a) > POINTS, f"{len(a)} rows")
    elif extension == "json":
        a, b = untimed(json.loads(pathlib.Path(serial).read_text())), untimed(
            json.loads(pathlib.Path(parallel).read_text()))
        check(len(a["points"]) == POINTS, f"{len(a['points'])} points")
    else:
        a, b = db_rows(serial), db_rows(parallel)
        check(all(row[3] == "done" for row in a[1]) and len(a[1]) == POINTS, "serial not done")
    check(a == b, f"{extension}: sphbim-mpi's output differs from sphbim sweep's")


def case_identical_csv(d):
    identical(d, "csv")


def case_identical_json(d):
    identical(d, "json")


def case_identical_db(d):
    identical(d, "db")


def killed_run(d, out):
    """A run whose rank 2 dies after 12 points, in its second batch of 6 (each point takes
    over 40 ms, so both workers have sent a batch by then): the job ends, non-zero, and the
    file is whole."""
    spec = write_spec(d, UNIFORM)
    p = mpi(["sweep", spec, "--out", out, "--time-min-seconds", "0.02"],
            env={"SPHBIM_MPI_TEST_ABORT": "2:12"})
    check(p.returncode != 0, f"the killed run exited 0\n{p.stderr}")
    held = done_count(out)
    check(6 <= held < POINTS, f"the killed run left {held} of {POINTS} points done")
    print(f"the killed run left {held} of {POINTS} points done")
    return spec, held


def case_resume_after_killed_rank(d):
    out = str(d / "resumed.db")
    spec, held = killed_run(d, out)
    # The rerun computes exactly the points missing, and the file is the serial run's.
    p = mpi(["sweep", spec, "--out", out], expect=0)
    check(f"held {held} of {POINTS} points already" in p.stderr, p.stderr)
    check(f" {POINTS - held} points computed on 2 workers" in p.stderr, p.stderr)
    serial = str(d / "serial.db")
    run([SPHBIM, "sweep", spec, "--out", serial], expect=0)
    check(db_rows(out) == db_rows(serial), "the resumed file differs from the serial run's")
    # A third run finds nothing to do.
    p = mpi(["sweep", spec, "--out", out], expect=0)
    check(" 0 points computed" in p.stderr, p.stderr)


def case_serial_resumes_the_same_file(d):
    # sphbim sweep resumes what sphbim-mpi left, the same way (one mechanism: the .db writer).
    out = str(d / "resumed.db")
    spec, held = killed_run(d, out)
    p = run([SPHBIM, "sweep", spec, "--out", out], expect=0)
    check(f"holds {held} of {POINTS} points already; computing the {POINTS - held} left"
          in p.stderr, p.stderr)
    check(f"sweep: {POINTS - held} points in" in p.stderr, p.stderr)
    serial = str(d / "serial.db")
    run([SPHBIM, "sweep", spec, "--out", serial], expect=0)
    check(db_rows(out) == db_rows(serial), "the resumed file differs from the serial run's")


def case_another_spec_is_refused(d):
    out = str(d / "resumed.db")
    killed_run(d, out)
    before = db_rows(out)
    other = write_spec(d, {"axes": [{"key": "particles.R_over_dx", "list": [2, 3, 4]}]}, "b.json")
    for args in (["mpirun", "--oversubscribe", "-n", "3", SPHBIM_MPI], [SPHBIM]):
        p = run(args + ["sweep", other, "--out", out], expect=2)
        check("--out" in p.stderr and "unfinished" in p.stderr, p.stderr)
    check(db_rows(out) == before, "the refused run changed the file")


def case_failed_point_recorded(d):
    spec = write_spec(d)
    env = {"SPHBIM_MPI_TEST_FAIL": "7"}
    reason = "test hook SPHBIM_MPI_TEST_FAIL: point 7"
    p = mpi(["sweep", spec, "--out", str(d / "f.db")], env=env, expect=4)
    check(f"point 7 failed: {reason}" in p.stderr and "1 failed" in p.stderr, p.stderr)
    _, rows = db_rows(str(d / "f.db"))
    check([(r[0], r[3], r[4]) for r in rows if r[3] != "done"] == [(7, "failed", reason)],
          f"failed points: {[r for r in rows if r[3] != 'done']}")
    check(sum(r[3] == "done" for r in rows) == POINTS - 1, "the other points are not all done")
    mpi(["sweep", spec, "--out", str(d / "f.json")], env=env, expect=4)
    points = json.loads((d / "f.json").read_text())["points"]
    check([q["index"] for q in points] == list(range(POINTS)), "json: points missing")
    check(points[7].get("error") == reason and "result" not in points[7], f"json: {points[7]}")
    check(all("result" in q for i, q in enumerate(points) if i != 7), "json: results missing")


def refused(d, args, words, ranks=3, out=None):
    p = mpi(args, expect=2, ranks=ranks)
    for word in words:
        check(word in p.stderr, f"no {word!r} in:\n{p.stderr}")
    left = sorted(f.name for f in d.iterdir() if not f.name.endswith(".json"))
    check(left == ([] if out is None else out), f"left behind: {left}")


def case_bad_input(d):
    spec = write_spec(d)
    one = write_spec(d, {"axes": [{"key": "particles.R_over_dx", "list": [2, 3]}]}, "two.json")
    bad = write_spec(d, {"axes": [{"key": "particles.R_over_dxx", "list": [2, 3, 4]}]}, "bad.json")
    refused(d, ["sweep", one, "--out", str(d / "o.csv")], ["ranks", "4 ranks", "at most 3"],
            ranks=4)
    refused(d, ["sweep", bad, "--out", str(d / "o.csv")], ["particles.R_over_dxx"])
    refused(d, ["sweep", spec, "--out", str(d / "o.txt")], ["--out", "unsupported extension"])
    refused(d, ["sweep", spec, "--out", str(d / "o.csv"), "--bogus"], ["--bogus"])
    refused(d, ["sweep", spec, "--out", str(d / "o.csv")], ["needs at least 2"], ranks=1)
    # Another process holds the .db file (store::FileLock's flock on FILE.db-lock).
    with open(d / "o.db-lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        refused(d, ["sweep", spec, "--out", str(d / "o.db")], ["--out", "in use"],
                out=["o.db-lock"])


def main():
    case = globals().get(f"case_{CASE}")
    if case is None:
        sys.exit(f"mpi_sweep_test: no case {CASE}")
    with tempfile.TemporaryDirectory() as tmp:
        try:
            case(pathlib.Path(tmp))
        except (Failure, subprocess.TimeoutExpired) as e:
            sys.exit(f"mpi_sweep_test {CASE}: FAILED: {e}")
    print(f"mpi_sweep_test {CASE}: passed")


if __name__ == "__main__":
    main()
