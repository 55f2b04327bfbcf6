rover-mdp-solve(1) "rover-mdp @VERSION@"

# NAME

rover-mdp-solve - solve the full model on a grid: certified upper bound,
greedy policy, lower bound

# SYNOPSIS

*rover-mdp solve* [_OPTIONS_]

# DESCRIPTION

*rover-mdp solve* solves the full model (not the learners' abstraction) by
finite-horizon dynamic programming over cells of time and battery, for the
macro actions or the primitive ones. It prints an upper bound on the value
of every policy, certified by the grid's optimistic rounding, and the mean
return of the grid's greedy policy over *--episodes* simulated days, a lower
bound with its standard error: the optimum lies between them. *--out* saves
the greedy policy as a solver-policy file. A grid whose memory estimate
exceeds *--memory-limit* is refused before any work. A progress line shows
the share of the time slices solved on a terminal.

# OPTIONS

@OPTIONS solve@

# EXIT STATUS

*0* on success, *1* when the model or grid is refused or a file cannot be
written, *2* on a usage error.

# FILES

_FILE_ of *--out*
	A solver-policy file (solver.md), written atomically.

_FILE_ of *--export*
	The grid's optimistic MDP as sparse text (solver.md).

# EXAMPLES

```
rover-mdp solve --actions macro
rover-mdp solve --time-step 0.0625 --battery-step 0.2 \
    --out opt.policy
```

# SEE ALSO

*rover-mdp*(1), *rover-mdp-evaluate*(1), *rover-mdp-experiment*(1)
