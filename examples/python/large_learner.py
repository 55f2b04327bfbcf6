#!/usr/bin/python3
"""Save or load a learner of many abstract states (docs/performance.md).

    PYTHONPATH=bindings/python /usr/bin/python3 examples/python/large_learner.py save FILE
    PYTHONPATH=bindings/python /usr/bin/python3 examples/python/large_learner.py load FILE

`save` creates a learner over 1000 time x 1000 battery bins x 10 importance
values (10,000,000 abstract states, the most ROVER_MAX_ABSTRACT_STATES
allows), learns one episode and saves it; `load` loads it back and checks
its size. Each prints the time of its steps; run them under /usr/bin/time -v
for the peak memory.
"""
import argparse
import sys
import time

import rover_mdp as rm


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("step", choices=["save", "load"])
    ap.add_argument("file")
    ap.add_argument("--time-bins", type=int, default=1000)
    ap.add_argument("--battery-bins", type=int, default=1000)
    a = ap.parse_args(argv)
    model = rm.Model()
    t0 = time.perf_counter()
    if a.step == "save":
        learner = rm.Learner(model, rm.Abstraction(model, a.time_bins, a.battery_bins), seed=1)
        learner.run(1)
        t1 = time.perf_counter()
        learner.save(a.file)
        t2 = time.perf_counter()
        print(f"create and learn 1 episode: {t1 - t0:.2f} s; save: {t2 - t1:.2f} s")
    else:
        learner = rm.Learner.load(a.file, model)
        t1 = time.perf_counter()
        states = learner.n_states
        print(f"load: {t1 - t0:.2f} s; {states} abstract states, {learner.episodes} episodes")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
