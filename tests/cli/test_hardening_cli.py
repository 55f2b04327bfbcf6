#!/usr/bin/python3
"""Hardening, round three (docs/hardening.md#hardening_round3): the command's
writers, its checks before the work, and the solver-policy reader.

Usage: test_hardening_cli.py ROVER_MDP_BINARY WORK_DIR GROUP
GROUP is one of:
  writers   every file the command writes (solve --export and --out, learn
            --out, calibrate --out, experiment --plot's JSON) goes through
            the atomic save:
            a symlink at the destination is replaced, not followed; a FIFO
            is refused at once; a full file system (a 64 KiB tmpfs when this
            runs as root and mount works, else skipped) leaves the old file
            whole and no temporary behind;
  before    every destination is checked before the work, a failure prints
            nothing on standard output, and empty or repeated values are
            refused like everywhere else;
  values    solver-policy files: NaN or infinite values behind a valid
            checksum, header sizes whose products wrap, steps whose cell
            count does not fit an integer.
"""
import json
import os
import shutil
import stat
import struct
import subprocess
import sys
import time

BIN = os.path.abspath(sys.argv[1])
WORK = os.path.abspath(sys.argv[2])
GROUP = sys.argv[3]
shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)

failures = []
# The source tree's plotting script (as tests/cli/test_experiment_plot.py uses it).
os.environ.setdefault("ROVER_MDP_EXPERIMENT_PLOT",
                      os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts",
                                   "experiment_plot.py"))


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)
    return cond


def run(*args, env=None, timeout=600):
    e = dict(os.environ)
    if env:
        e.update(env)
    t0 = time.monotonic()
    try:
        r = subprocess.run([BIN, *args], capture_output=True, text=True, cwd=WORK, env=e, timeout=timeout)
    except subprocess.TimeoutExpired:
        # A plain open of a FIFO blocks forever; work before a check takes long.
        r = subprocess.CompletedProcess([BIN, *args], -9, "", f"(killed after {timeout} s)\n")
    r.seconds = time.monotonic() - t0
    return r


def ok(*args, **kw):
    r = run(*args, **kw)
    check(r.returncode == 0, f"rover-mdp {' '.join(args)}: exit {r.returncode}, stderr {r.stderr!r}")
    return r


def fails(code, args, *needles, within=None, env=None):
    """A failure: the exit code, one 'rover-mdp: error:' line, nothing on stdout."""
    r = run(*args, env=env, timeout=120 if within is None else 2 * within)
    name = "rover-mdp " + " ".join(args)
    check(r.returncode == code, f"{name}: exit {r.returncode}, expected {code} (stderr {r.stderr!r})")
    check(r.stdout == "", f"{name}: stdout must be empty on failure, got {r.stdout[:200]!r}")
    check(r.stderr.startswith("rover-mdp: error: ") and r.stderr.count("\n") == 1,
          f"{name}: expected one error line, got {r.stderr!r}")
    for n in needles:
        check(n.lower() in r.stderr.lower(), f"{name}: message should mention {n!r}: {r.stderr!r}")
    if within is not None:
        check(r.seconds < within, f"{name}: took {r.seconds:.1f} s; the check must come before the work")
    return r


def path(*parts):
    return os.path.join(WORK, *parts)


def write(name, text):
    with open(path(name), "w") as f:
        f.write(text)
    return path(name)


def read(p):
    with open(p, "rb") as f:
        return f.read()


def temporaries(folder):
    return [n for n in os.listdir(folder) if n.startswith(".rover-tmp.")]


SMALL = '{"day_length": 1, "storage_capacity": 1}'
# The default model's coarsest legal grid (the shortest action lasts 0.107 h).
COARSE = ["--time-step", "0.1", "--battery-step", "10"]
TINY_EXPERIMENT = ["--learners", "mc", "--actions", "macro", "--seeds", "1", "--episodes", "200", "--first", "100",
                   "--eval-episodes", "20", "--final-episodes", "20", "--threads", "1"]


# --- writers -------------------------------------------------------------------

def writers():
    """(name, argv with DEST for the destination, seconds it may take)."""
    small = write("small.json", SMALL)
    return [
        ("solve --export", ["solve", "--params", small, "--time-step", "0.1", "--battery-step", "5", "--episodes", "10",
                            "--threads", "1", "--export", "DEST"]),
        ("solve --out", ["solve", "--params", small, "--time-step", "0.1", "--battery-step", "5", "--episodes", "10",
                         "--threads", "1", "--out", "DEST"]),
        ("learn --out", ["learn", "--episodes", "100", "--out", "DEST"]),
        ("calibrate --out", ["calibrate", "--iterations", "1", "--episodes", "100", "--threads", "1", "--out", "DEST"]),
    ]


def with_dest(argv, dest):
    return [dest if a == "DEST" else a for a in argv]


def try_tmpfs(mountpoint, size):
    """A small tmpfs, or None when this process may not mount one (CI)."""
    os.makedirs(mountpoint, exist_ok=True)
    if os.geteuid() != 0 or not shutil.which("mount"):
        return None
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", mountpoint], capture_output=True)
    return mountpoint if r.returncode == 0 else None


def fill(folder):
    """Fills a file system until a write fails (leaves at most a few bytes)."""
    with open(os.path.join(folder, "filler"), "wb", buffering=0) as f:
        for chunk in (65536, 4096, 512, 64, 8, 1):
            try:
                while True:
                    f.write(b"x" * chunk)
            except OSError:
                pass


def group_writers():
    for name, argv in writers():
        # A symlink at the destination is replaced by the new file; its target is untouched.
        victim = write("victim-" + name.replace(" ", "_"), "precious\n")
        dest = path("link-" + name.replace(" ", "_").replace("-", ""))
        os.symlink(victim, dest)
        ok(*with_dest(argv, dest))
        check(read(victim) == b"precious\n", f"{name}: the symlink's target was overwritten")
        check(not os.path.islink(dest) and os.path.isfile(dest), f"{name}: the symlink was not replaced by a file")
        # A symlink to a device is refused before anything runs.
        dev = path("dev-" + name.replace(" ", "_"))
        os.symlink("/dev/full", dev)
        fails(1, with_dest(argv, dev), "character device", within=20)
        check(os.path.islink(dev), f"{name}: the symlink to /dev/full was removed")
        # A FIFO is refused at once (a plain open would block forever).
        fifo = path("fifo-" + name.replace(" ", "_"))
        os.mkfifo(fifo)
        fails(1, with_dest(argv, fifo), "FIFO", within=20)
        check(stat.S_ISFIFO(os.lstat(fifo).st_mode), f"{name}: the FIFO was replaced")
        check(not temporaries(WORK), f"{name}: temporaries left in {WORK}: {temporaries(WORK)}")

    # experiment --plot DIR: a symlink at DIR/learners.json is replaced, not followed
    # (a plotting script that fails keeps the run short; the JSON is saved before it runs).
    victim = write("victim-plot", "precious\n")
    os.makedirs(path("plot-link"))
    os.symlink(victim, path("plot-link", "learners.json"))
    failing = write("failing_plot.py", "import sys\nsys.exit(3)\n")
    fails(1, ["experiment", "learners", *TINY_EXPERIMENT, "--plot", path("plot-link")], "plotting failed",
          env={"ROVER_MDP_EXPERIMENT_PLOT": failing})
    check(read(victim) == b"precious\n", "experiment --plot: the symlink's target was overwritten")
    check(os.path.isfile(path("plot-link", "learners.json")) and not os.path.islink(path("plot-link", "learners.json")),
          "experiment --plot: the symlink at learners.json was not replaced by the document")

    # A full file system: the old file stays whole, no temporary is left.
    if os.geteuid() != 0 or not shutil.which("mount"):
        print("skipped: the full file system cases need root and mount (a small tmpfs)")
        return
    for name, argv in writers():
        probe = path("probe-" + name.replace(" ", "_"))
        ok(*with_dest(argv, probe))
        mnt = try_tmpfs(path("full-" + name.replace(" ", "_")), str(os.path.getsize(probe) + 65536))
        if mnt is None:
            print("skipped: mount -t tmpfs failed here")
            return
        try:
            dest = os.path.join(mnt, "out")
            ok(*with_dest(argv, dest))
            good = read(dest)
            fill(mnt)
            # A save with more to write than the space left (learn's file has
            # the same size each time: more time bins).
            if name == "learn --out":
                bigger = argv[:-2] + ["--time-bins", "60", "--out", "DEST"]
            elif name == "calibrate --out":
                bigger = argv  # the file system is full to the last byte
            else:
                bigger = [a if a != "5" else "2.5" for a in argv]  # twice the battery cells
            r = run(*with_dest(bigger, dest))
            check(r.returncode == 1 and r.stdout == "", f"{name} on a full file system: exit {r.returncode}, "
                                                         f"stdout {r.stdout[:100]!r}, stderr {r.stderr!r}")
            check("No space left" in r.stderr, f"{name} on a full file system: {r.stderr!r}")
            check(read(dest) == good, f"{name}: the old file changed after a failed save on a full file system")
            check(not temporaries(mnt), f"{name}: temporaries left on the full file system: {temporaries(mnt)}")
        finally:
            subprocess.run(["umount", mnt])
    # experiment --plot DIR: DIR/learners.json on a full file system.
    mnt = try_tmpfs(path("full-plot"), "64k")
    if mnt is None:
        return
    try:
        plot_dir = os.path.join(mnt, "plot")
        os.makedirs(plot_dir)
        fill(mnt)
        fails(1, ["experiment", "learners", *TINY_EXPERIMENT, "--format", "json", "--plot", plot_dir],
              "No space left")
        check(not temporaries(plot_dir), f"experiment --plot: temporaries left: {temporaries(plot_dir)}")
    finally:
        subprocess.run(["umount", mnt])


# --- before the work ------------------------------------------------------------

def group_before():
    nodir = path("missing", "x")
    # solve: --out and --export are checked before the solve and its episodes.
    fails(1, ["solve", "--out", nodir + ".pol", "--episodes", "1e8"], "--out", "nothing was run", within=30)
    fails(1, ["solve", "--export", nodir + ".txt", "--actions", "primitive", "--episodes", "1e8"], "--export",
          "nothing was run", within=30)
    # experiment --plot: a file in DIR's place, or an unwritable DIR, before the experiment.
    afile = write("a-file", "x")
    fails(1, ["experiment", "learners", "--plot", afile, "--episodes", "1e7"], "--plot", within=30)
    fails(1, ["experiment", "variants", "--plot", afile, "--learn-episodes", "1e7"], "--plot", within=30)
    os.makedirs(path("plotdir"))
    os.mkfifo(path("plotdir", "learners.json"))
    fails(1, ["experiment", "learners", "--plot", path("plotdir"), "--episodes", "1e7"], "FIFO", within=30)
    # --format json: a plot that fails at the end prints no JSON (cli.md: a failure prints nothing on stdout).
    failing = write("failing_plot.py", "import sys\nsys.exit(3)\n")
    env = {"ROVER_MDP_EXPERIMENT_PLOT": failing}
    fails(1, ["experiment", "learners", *TINY_EXPERIMENT, "--format", "json", "--plot", path("out1")], "plotting failed",
          env=env)
    fails(1, ["experiment", "variants", "--candidates", "1", "--episodes", "20", "--learn-episodes", "100", "--no-solver",
              "--threads", "1", "--format", "json", "--plot", path("out2")], "plotting failed", env=env)
    # Empty values are refused, not ignored.
    fails(2, ["learn", "--warm-start-policy", "", "--out", path("l.json")], "--warm-start-policy", "empty")
    fails(2, ["experiment", "learners", "--plot", ""], "--plot", "empty")
    fails(2, ["experiment", "variants", "--plot", ""], "--plot", "empty")
    fails(2, ["calibrate", "--free", ""], "--free", "empty")
    # Repeated list items are refused, as every reader refuses a key given twice.
    fails(2, ["experiment", "variants", "--candidates", "2,2"], "--candidates", "twice")
    fails(2, ["experiment", "variants", "--candidates", "1,2,02"], "--candidates", "twice")
    fails(2, ["calibrate", "--free", "wait_time,wait_time"], "--free", "twice")


# --- solver-policy values and sizes ----------------------------------------------

def fnv1a64(data):
    h = 0xcbf29ce484222325
    for b in data:
        h ^= b
        h = (h * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return h


def split_policy(p):
    data = read(p)
    nl = data.index(b"\n")
    return json.loads(data[:nl]), data[nl + 1:]


def write_policy(name, header, payload):
    header["payload"]["fnv1a64"] = "%016x" % fnv1a64(payload)
    with open(path(name), "wb") as f:
        f.write(json.dumps(header, separators=(",", ":")).encode() + b"\n" + payload)
    return path(name)


def rle(value, count):
    out = bytearray([value])
    while True:
        b = count & 0x7F
        count >>= 7
        out.append(b | (0x80 if count else 0))
        if not count:
            return bytes(out)


def group_values():
    good = path("good.pol")
    ok("solve", *COARSE, "--episodes", "10", "--threads", "1", "--out", good)
    header, payload = split_policy(good)
    rle_bytes, cells = header["payload"]["policy_rle_bytes"], header["payload"]["arrival_values"]
    for what, value in (("nan", float("nan")), ("inf", float("inf")), ("-inf", float("-inf"))):
        bad = bytearray(payload)
        struct.pack_into("<d", bad, rle_bytes + 8 * (cells // 2), value)
        p = write_policy(f"{what}.pol", dict(header), bytes(bad))
        fails(1, ["evaluate", "--policy", p, "--episodes", "10"], "arrival_values", "not a finite number")
        # learn --potential must neither run nor replace a good learner file.
        learner = path(f"learner-{what}.json")
        ok("learn", "--episodes", "50", "--out", learner)
        before = read(learner)
        fails(1, ["learn", "--episodes", "50", "--potential", p, "--out", learner], "not a finite number")
        check(read(learner) == before, f"learn --potential {what}.pol replaced the good learner file")
    # A variant's per-type values (floats), the same rule.
    k2 = write("k2.json", '{"candidate_sites": 2}')
    k2pol = path("k2.pol")
    ok("solve", "--params", k2, *COARSE, "--episodes", "10", "--threads", "1", "--out", k2pol)
    header2, payload2 = split_policy(k2pol)
    bad = bytearray(payload2)
    types_at = header2["payload"]["policy_rle_bytes"] + 8 * header2["payload"]["arrival_values"]
    struct.pack_into("<f", bad, types_at + 4 * 7, float("nan"))
    p = write_policy("k2-nan.pol", dict(header2), bytes(bad))
    fails(1, ["evaluate", "--params", k2, "--policy", p, "--episodes", "10"], "type_values", "not a finite number")

    # Sizes whose products wrap: 2^29 x 2^29 x 8 cells make 2^64 bytes of values, 0 in 64 bits.
    s7 = write("s7.json", '{"storage_capacity": 7}')
    n = 1 << 29
    wrap = {"format": "rover-mdp/solver-policy", "version": 1, "model_fingerprint": "0" * 16, "actions": "macro",
            "grid": {"time_step": 12.0 / n, "battery_step": 10.0 / n, "time_cells": n, "battery_cells": n,
                     "storage_levels": 8, "locals": 30},
            "upper": 1.0, "payload": {"policy_rle_bytes": 2, "arrival_values": n * n * 8}}
    p = write_policy("wrap.pol", wrap, rle(0, 1))
    r = fails(1, ["evaluate", "--params", s7, "--policy", p, "--episodes", "10", "--allow-model-mismatch"],
              "size does not match")
    check("INTERNAL" not in r.stderr and "reserve" not in r.stderr, f"wrapped sizes: {r.stderr!r}")
    # One cell with steps of 1e-300: the model's cell count (1.2e301) fits no grid.
    tiny = {"format": "rover-mdp/solver-policy", "version": 1, "model_fingerprint": "0" * 16, "actions": "macro",
            "grid": {"time_step": 1e-300, "battery_step": 1e-300, "time_cells": 1, "battery_cells": 1,
                     "storage_levels": 5, "locals": 30},
            "upper": 1.0, "payload": {"policy_rle_bytes": len(rle(0, 150)), "arrival_values": 5}}
    p = write_policy("tiny.pol", tiny, rle(0, 150) + struct.pack("<5d", *([1.0] * 5)))
    fails(1, ["evaluate", "--policy", p, "--episodes", "10", "--allow-model-mismatch"], "does not fit")


GROUPS = {"writers": group_writers, "before": group_before, "values": group_values}
GROUPS[GROUP]()
if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print(f"cli hardening {GROUP}: all passed")
