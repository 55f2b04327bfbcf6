rover-mdp-sweep-mpi(1) "rover-mdp @VERSION@"

# NAME

rover-mdp-sweep-mpi - the sweep of rover-mdp sweep across the ranks of an
MPI job

# SYNOPSIS

*mpirun* *-n* _N_ *rover-mdp-sweep-mpi* _SPEC_ *--out* _DIR_ [_OPTIONS_]

# DESCRIPTION

*rover-mdp-sweep-mpi* runs the cells of a sweep file over the ranks of an MPI
job. Every rank takes the next cell from one atomic counter on rank 0 and
appends its result to its own _DIR_/results.rank-R.jsonl; at the end rank 0
merges them into _DIR_/results.jsonl and writes _DIR_/summary.csv, the same
lines as *rover-mdp sweep* writes. Started again, it runs only the cells not
done. Rank 0 shows a progress line of the cells done across the ranks, with
an estimate of the time left, when its standard error is a terminal or with
*--progress*; under mpirun it usually is not.

# OPTIONS

@OPTIONS@

# EXIT STATUS

*0* on success, *1* when the sweep file is invalid, a rank reads another
file than rank 0, or the folder cannot be written, *2* on a usage error.

# FILES

_DIR_, on a file system every rank sees
	results.rank-R.jsonl while running; results.jsonl and summary.csv.

# EXAMPLES

As root, Open MPI also needs OMPI_ALLOW_RUN_AS_ROOT=1 and
OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 in the environment.

```
mpirun -n 4 rover-mdp-sweep-mpi battery.json --out battery-sweep \
    --progress
```

# SEE ALSO

*rover-mdp-sweep*(1), *mpirun*(1)
