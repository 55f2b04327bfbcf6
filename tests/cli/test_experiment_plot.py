#!/usr/bin/python3
"""`rover-mdp experiment learners --plot DIR` and `experiment variants --plot
DIR` (docs/learners.md, docs/variants.md, scripts/experiment_plot.py).

Usage: test_experiment_plot.py ROVER_MDP_BINARY WORK_DIR

Tiny experiments (seconds): each writes DIR/<experiment>.json, the same
document as --format json, and DIR/<experiment>.png, a PNG of the size the
script draws with something drawn on it. Exits 77 (skipped) when
/usr/bin/python3 has no matplotlib, which the plots need.
"""
import json
import os
import struct
import subprocess
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image
except ImportError:
    print("matplotlib is missing: skipped (apt-get install python3-matplotlib)")
    sys.exit(77)

BIN = os.path.abspath(sys.argv[1])
WORK = os.path.abspath(sys.argv[2])
os.makedirs(WORK, exist_ok=True)
SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "experiment_plot.py")
ENV = dict(os.environ, ROVER_MDP_EXPERIMENT_PLOT=SCRIPT)
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)
    return cond


def run(args, env=ENV):
    return subprocess.run([BIN, *args], capture_output=True, text=True, cwd=WORK, env=env)


def check_png(path, width, height):
    """A PNG of width x height pixels (the script's figure size at 100 dpi),
    of plausible size, that decodes, with more than a background on it."""
    if not check(os.path.exists(path), f"{path} missing"):
        return
    data = open(path, "rb").read()
    check(data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG signature")
    check(data[12:16] == b"IHDR", f"{path}: no IHDR chunk first")
    w, h = struct.unpack(">II", data[16:24])
    check((w, h) == (width, height), f"{path}: {w} x {h} pixels, expected {width} x {height}")
    check(10_000 < len(data) < 2_000_000, f"{path}: {len(data)} bytes")
    img = matplotlib.image.imread(path)
    check(img.shape[:2] == (height, width), f"{path}: decodes to {img.shape}")
    colours = {tuple(px) for px in img.reshape(-1, img.shape[2])[::7]}
    check(len(colours) > 20, f"{path}: only {len(colours)} colours: nothing drawn?")


# experiment learners, JSON on stdout: the same document in DIR/learners.json
# (the macro actions only: the primitive solve for its bound would cost
# seconds, more under the sanitizers).
d = os.path.join(WORK, "learners")
tiny = ["experiment", "learners", "--seeds", "2", "--episodes", "2000", "--first", "200", "--eval-episodes", "200",
        "--final-episodes", "400", "--learners", "mc,q", "--actions", "macro", "--threads", "2"]
r = run([*tiny, "--format", "json", "--plot", d])
if check(r.returncode == 0, f"learners --plot: exit {r.returncode}, {r.stderr!r}"):
    out = json.loads(r.stdout)
    with open(os.path.join(d, "learners.json"), encoding="utf-8") as f:
        saved = json.load(f)
    check(out == saved, "DIR/learners.json differs from the --format json output")
    check([x["name"] for x in saved["learners"]] == ["mc", "q"], "learners")
    check_png(os.path.join(d, "learners.png"), 900, 600)

# The learners plot's interval and colours, from the script's own functions:
# with 2 seeds the t interval (t = 12.7) would run far outside what a mean
# return can be; it is clipped to [0, the action set's solver upper bound],
# the plot says so, and every learner has a colour of its own.
import importlib.util  # noqa: E402

spec = importlib.util.spec_from_file_location("experiment_plot", SCRIPT)
plot = importlib.util.module_from_spec(spec)
spec.loader.exec_module(plot)
doc2 = {"seeds": 2, "optimum": {"macro": {"upper": 173.9}, "primitive": {"upper": 190.2}}}
check(plot.clipped_interval(150.0, 300.0, plot.upper_bound(doc2, "macro")) == (0.0, 173.9),
      "a 2-seed interval of a macro learner is clipped to [0, the macro upper bound]")
check(plot.clipped_interval(150.0, 300.0, plot.upper_bound(doc2, "primitive")) == (0.0, 190.2),
      "a 2-seed interval of a primitive learner is clipped to [0, the primitive upper bound]")
check(plot.upper_bound({"optimum": {"primitive": {"upper": 190.2}}}, "macro") == 190.2,
      "the primitive bound also bounds a macro learner")
check(plot.upper_bound({"optimum": {"macro": {"upper": 173.9}}}, "primitive") is None,
      "the macro bound does not bound a primitive learner")
check(plot.clipped_interval(150.0, 2.0, 173.9) == (148.0, 152.0), "a narrow interval is left as it is")
check(plot.clipped_interval(-5.0, 1.0, None) == (0.0, 0.0), "an interval below 0 is empty at 0")
note = plot.interval_note(2, True)
check("clipped" in note and "2 seeds" in note and "more --seeds" in note, f"the 2-seed note: {note!r}")
check("no interval" in plot.interval_note(1, False), "the one-seed note")
check("clipped" not in plot.interval_note(10, False) and "more --seeds" not in plot.interval_note(10, False),
      "the note of a 10-seed run with nothing clipped")
colours = plot.learner_colours(11)
check(len(set(colours)) == 11, f"11 learners, {len(set(colours))} colours")

# experiment variants, table on stdout (unchanged by --plot), with the solver's bracket.
d = os.path.join(WORK, "variants")
small = ["experiment", "variants", "--candidates", "1,2", "--episodes", "300", "--learn-episodes", "2000",
         "--time-step", "0.1", "--battery-step", "0.4", "--threads", "2"]
r = run([*small, "--plot", d])
if check(r.returncode == 0, f"variants --plot: exit {r.returncode}, {r.stderr!r}"):
    check("value of information" in r.stdout, f"variants --plot: table {r.stdout!r}")
    with open(os.path.join(d, "variants.json"), encoding="utf-8") as f:
        saved = json.load(f)
    check([(c["candidate_sites"], c["difficulty"]) for c in saved["cells"]]
          == [(1, "observed"), (1, "hidden"), (2, "observed"), (2, "hidden")], "variants cells")
    check(isinstance(saved["cells"][0]["solver"], dict), "the base cell has the solver's bracket")
    check_png(os.path.join(d, "variants.png"), 1300, 550)
    plain = run(small)
    check(plain.returncode == 0 and plain.stdout == r.stdout, "--plot changes the table")

# A missing script is refused before the experiment runs.
missing = os.path.join(WORK, "no-such-plot.py")
r = run([*tiny, "--plot", os.path.join(WORK, "never")], env=dict(os.environ, ROVER_MDP_EXPERIMENT_PLOT=missing))
check(r.returncode == 1 and missing in r.stderr and r.stdout == "", f"missing script: {r.returncode} {r.stderr!r}")
check(not os.path.exists(os.path.join(WORK, "never")), "a refused --plot created its folder")
# A script that fails: the command fails, naming it.
bad = os.path.join(WORK, "fails.py")
with open(bad, "w", encoding="utf-8") as f:
    f.write("import sys\nsys.exit(3)\n")
r = run([*small[:4], "--episodes", "50", "--learn-episodes", "50", "--no-solver", "--plot", os.path.join(WORK, "bad")],
        env=dict(os.environ, ROVER_MDP_EXPERIMENT_PLOT=bad))
check(r.returncode == 1 and "plotting failed" in r.stderr and bad in r.stderr, f"failing script: {r.stderr!r}")

if failures:
    print(f"{len(failures)} failure(s)")
    sys.exit(1)
print("ok")
