rover-mdp-benchmark(1) "rover-mdp @VERSION@"

# NAME

rover-mdp-benchmark - score a policy on the reserved evaluation episodes,
normalised between the best threshold policy and the optimum

# SYNOPSIS

*rover-mdp benchmark* *--policy* _POLICY_ [_OPTIONS_]

# DESCRIPTION

*rover-mdp benchmark* evaluates a policy on the benchmark protocol's
episodes: 100 streams whose seeds the library reserves for evaluation, which
*rover-mdp learn* refuses to learn on. It prints the mean return, its
standard error and 95% interval, and a normalised score: 0 at the best
threshold policy, 100 at the optimum, given as an interval because the
optimum is known only to lie in the solver's certified bracket. The
reference figures come from a versioned file installed with the package
(benchmark.md in the documentation says how it is made).

# OPTIONS

@OPTIONS benchmark@

# EXIT STATUS

*0* on success, *1* when the policy or the reference file is refused, *2* on
a usage error.

# FILES

_/usr/share/rover-mdp/benchmark_reference.json_
	The reference figures (under the install prefix); *--reference* or
	*ROVER_MDP_BENCHMARK_REFERENCE* names another.

# EXAMPLES

```
rover-mdp benchmark --policy threshold:3
rover-mdp learn --seed 1 --out learned.json
rover-mdp benchmark --policy learned.json --format json
```

# SEE ALSO

*rover-mdp*(1), *rover-mdp-evaluate*(1), *rover-mdp-learn*(1),
*rover-mdp-solve*(1)
