rover-mdp-reproduce(1) "rover-mdp @VERSION@"

# NAME

rover-mdp-reproduce - run the paper's experiments end to end, each figure
beside the paper's

# SYNOPSIS

*rover-mdp reproduce* [_OPTIONS_]

# DESCRIPTION

*rover-mdp reproduce* runs what the paper reports and prints each figure
beside the paper's: Table 2 (the threshold policies, with the paper's 500
episodes and with more), the learned policy of first-visit Monte Carlo
control (1,000,000 episodes, 6 time bins) and its t-test against the best
threshold, and the solver's bounds on the optimum for both action sets.
Every part has a seed of its own derived from *--seed* (cli.md lists them).
It takes some minutes; a progress line shows each part on a terminal.

# OPTIONS

@OPTIONS reproduce@

# EXIT STATUS

*0* on success, *1* when the parameter file cannot be read, *2* on a usage
error.

# FILES

@DOCDIR@/reproduction.md
	The figures this prints, with the paper's, and how they compare.

# EXAMPLES

```
rover-mdp reproduce
rover-mdp reproduce --learning-seeds 10 --format json
```

# SEE ALSO

*rover-mdp*(1), *rover-mdp-thresholds*(1), *rover-mdp-learn*(1),
*rover-mdp-solve*(1)
