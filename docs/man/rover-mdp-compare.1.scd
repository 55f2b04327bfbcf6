rover-mdp-compare(1) "rover-mdp @VERSION@"

# NAME

rover-mdp-compare - compare two policies with a two-sample t-test

# SYNOPSIS

*rover-mdp compare* *--a* _POLICY_ *--b* _POLICY_ [_OPTIONS_]

# DESCRIPTION

*rover-mdp compare* evaluates policies A and B and tests whether their mean
returns differ: Student's t-test by default, Welch's with *--welch*, or the
paired test on the same episodes with *--paired*. It prints both summaries,
the difference A - B with its confidence interval, t, the degrees of freedom
and the p-value. A policy is *threshold:*_K_ or a policy, learner or
solver-policy file.

# OPTIONS

@OPTIONS compare@

# EXIT STATUS

*0* on success, whatever the test finds; *1* when a file cannot be read or
was made for another model; *2* on a usage error.

# FILES

_POLICY_ files
	Policy, learner or solver-policy files (formats.md).

# EXAMPLES

```
rover-mdp compare --a learned.json --b threshold:3 --welch
rover-mdp compare --a threshold:2 --b threshold:3 --paired
```

# SEE ALSO

*rover-mdp*(1), *rover-mdp-evaluate*(1)
