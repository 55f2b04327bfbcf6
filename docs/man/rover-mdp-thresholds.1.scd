rover-mdp-thresholds(1) "rover-mdp @VERSION@"

# NAME

rover-mdp-thresholds - evaluate every threshold policy 0..9 (Table 2 of the
paper)

# SYNOPSIS

*rover-mdp thresholds* [_OPTIONS_]

# DESCRIPTION

A threshold policy K investigates a site on arrival when its importance is at
least K, and leaves it otherwise. *rover-mdp thresholds* evaluates K = 0 to 9
by Monte Carlo simulation, threshold K on the episodes of seed S + K, and
prints each one's mean return, standard deviation and standard error, with
the best marked. The results do not depend on *--threads*.

# OPTIONS

@OPTIONS thresholds@

# EXIT STATUS

*0* on success, *1* when the parameter file cannot be read or is invalid,
*2* on a usage error.

# FILES

_FILE_ of *--params*
	A parameter file (JSON, format rover-mdp/params; formats.md).

# EXAMPLES

The figures of docs/reproduction.md (and the reference output of the
project's tests):

```
rover-mdp thresholds --episodes 100000 --seed 7 --format json
```

# SEE ALSO

*rover-mdp*(1), *rover-mdp-evaluate*(1), *rover-mdp-reproduce*(1)
