rover-mdp-sweep(1) "rover-mdp @VERSION@"

# NAME

rover-mdp-sweep - evaluate a parameter x policy x seed grid, resumably

# SYNOPSIS

*rover-mdp sweep* _SPEC_ *--out* _DIR_ [_OPTIONS_]

*rover-mdp sweep* *--status* _DIR_ | *--plot* _DIR_

# DESCRIPTION

A sweep file names parameter values, policies (threshold policies, policy
files, or learning runs) and seeds; every combination is a cell.
*rover-mdp sweep* evaluates the cells, up to *--threads* at once, and
appends one JSON line per cell to _DIR_/results.jsonl as it finishes, then
writes _DIR_/summary.csv. Started again on the same folder it runs only the
cells not done, so an interrupted sweep loses at most the cells in flight.
A progress line shows the cells done of the total, with an estimate of the
time left, on a terminal.

# OPTIONS

@OPTIONS sweep@

# EXIT STATUS

*0* on success, *1* when the sweep file is invalid or the folder cannot be
written (or was started with another sweep file, without *--force*), *2* on
a usage error.

# FILES

_SPEC_
	The sweep file (JSON, format rover-mdp/sweep; sweep.md).

_DIR_/results.jsonl, _DIR_/summary.csv
	One line per cell; the means and standard errors per parameter value
	and policy.

# EXAMPLES

```
rover-mdp sweep battery.json --out battery-sweep
rover-mdp sweep --status battery-sweep
rover-mdp sweep --plot battery-sweep
```

# SEE ALSO

*rover-mdp*(1), *rover-mdp-sweep-mpi*(1)
