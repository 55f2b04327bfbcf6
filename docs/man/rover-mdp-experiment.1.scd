rover-mdp-experiment(1) "rover-mdp @VERSION@"

# NAME

rover-mdp-experiment - the learners against the optimum; the model variants

# SYNOPSIS

*rover-mdp experiment learners* [_OPTIONS_]

*rover-mdp experiment variants* [_OPTIONS_]

# DESCRIPTION

*rover-mdp experiment learners* learns with every learner of *--learners*
from *--seeds* seeds, evaluates each greedy policy at log-spaced checkpoints
on common random numbers, and sets the final means against the solver's
bounds on the optimum, with Welch t-tests against the paper's learner (mc).
The runs are spread over *--threads* workers; the results do not depend on
their number. A progress line counts the episodes of all runs.

*rover-mdp experiment variants* measures the value of choice and of
information: for K candidate sites and the difficulty observed or hidden, the
best threshold policy, the paper's learner, a primitive learner and the
solver's bracket. A progress line counts the cells.

# OPTIONS

## experiment learners

@OPTIONS experiment learners@

## experiment variants

@OPTIONS experiment variants@

# EXIT STATUS

*0* on success, *1* when a file cannot be read or written, *2* on a usage
error.

# FILES

_DIR_ of *--plot*
	learners.png and learners.json, or variants.png and variants.json.

@DOCDIR@/learners.md, @DOCDIR@/variants.md
	The experiments' figures and the commands that made them.

# EXAMPLES

```
rover-mdp experiment learners --seeds 2 --episodes 100000
rover-mdp experiment variants --plot variants-out
```

# SEE ALSO

*rover-mdp*(1), *rover-mdp-learn*(1), *rover-mdp-solve*(1)
