rover-mdp-evaluate(1) "rover-mdp @VERSION@"

# NAME

rover-mdp-evaluate - evaluate one policy by Monte Carlo simulation

# SYNOPSIS

*rover-mdp evaluate* *--policy* _FILE_ [_OPTIONS_]

*rover-mdp evaluate* *--threshold* _K_ [_OPTIONS_]

# DESCRIPTION

*rover-mdp evaluate* runs the policy for *--episodes* days and prints the
mean return, its standard deviation and standard error, and the smallest and
largest return. Episode i of an evaluation with seed s is the simulator's
episode (s, i), so the result is the same on every machine and for every
*--threads*.

The policy is a policy file, a learner file (its greedy policy) or a
solver-policy file (*--policy*), or the threshold policy K (*--threshold*;
*--policy threshold:3* is refused with a message that says so). A file made
for another model is refused unless *--allow-model-mismatch* is given.

# OPTIONS

@OPTIONS evaluate@

# EXIT STATUS

*0* on success, *1* when a file cannot be read, is invalid or was made for
another model, *2* on a usage error.

# FILES

_FILE_ of *--policy*
	A policy, learner or solver-policy file (formats.md).

_FILE_ of *--params*
	A parameter file (formats.md).

# EXAMPLES

```
rover-mdp evaluate --threshold 3 --episodes 100000 --seed 7
rover-mdp evaluate --policy learned.json --format json
```

# SEE ALSO

*rover-mdp*(1), *rover-mdp-compare*(1), *rover-mdp-learn*(1),
*rover-mdp-thresholds*(1)
