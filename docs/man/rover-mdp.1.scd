rover-mdp(1) "rover-mdp @VERSION@"

# NAME

rover-mdp - the planetary-rover MDP of Bernstein et al. (2001): evaluate,
learn, solve and sweep its policies

# SYNOPSIS

*rover-mdp* _SUBCOMMAND_ [_OPTIONS_]

*rover-mdp* *--help* | *--version*

# DESCRIPTION

*rover-mdp* is the command-line front end of the rover-mdp library, which
implements Bernstein, Zilberstein, Washington and Bresina, _Planetary Rover
Control as a Markov Decision Process_ (2001): a rover that spends one day
visiting sites, and at each decides whether to take a picture, run its
spectrometer or move on, with time, battery and storage as its resources.

Each subcommand has its own page, *rover-mdp-*_SUBCOMMAND_(1), and
*rover-mdp* _SUBCOMMAND_ *--help* lists its options:

*reproduce*
	Run the paper's experiments end to end, each figure beside the paper's.

*thresholds*
	Evaluate every threshold policy 0..9 (Table 2 of the paper).

*learn*
	Learn a policy and save the learner.

*evaluate*, *compare*
	Evaluate one policy; compare two with a t-test.

*policy show*, *params show*, *params validate*
	Inspect policy, learner and parameter files.

*simulate*
	Trace one episode: states, decisions and rewards.

*solve*
	Solve the full model on a grid: a certified upper bound, the greedy
	policy and its simulated value.

*sweep*
	Evaluate a parameter x policy x seed grid, resumably.

*experiment learners*, *experiment variants*
	The learners against the optimum; the model variants.

*calibrate*
	Fit the model's parameters to the paper's Table 2 (only in builds that
	have it).

A misspelt subcommand or option is refused with the nearest valid name
(*unknown subcommand 'lern'; did you mean 'learn'?*). Every subcommand takes
*--progress* and *--quiet*: long work shows a progress line with an estimate
of the time left on standard error when it is a terminal, or anywhere with
*--progress*, and never with *--quiet*.

# OPTIONS

@OPTIONS@

# EXIT STATUS

*0*
	Success.

*1*
	A runtime or input error: a file that cannot be read, parsed or
	written, a failure of the library.

*2*
	A usage error: an unknown subcommand or option, a missing or repeated
	option, a malformed or out-of-range value.

*130*, *143*
	*learn --checkpoint-every* stopped by SIGINT or SIGTERM, its learner
	saved.

# FILES

@DOCDIR@
	The documentation (package rover-mdp-doc): cli.md describes every
	subcommand, model.md the model, formats.md the files the command reads
	and writes.

/usr/share/bash-completion/completions/rover-mdp
	Its bash completion: subcommands, options and their allowed values.

# EXAMPLES

The paper's results, beside its figures:

```
rover-mdp reproduce
```

The best threshold policy of the default model, and a learned policy
against it:

```
rover-mdp thresholds --episodes 100000 --seed 7
rover-mdp learn --seed 1 --out learned.json
rover-mdp compare --a learned.json --b threshold:3 --welch
```

# SEE ALSO

*rover-mdp-reproduce*(1), *rover-mdp-thresholds*(1), *rover-mdp-learn*(1),
*rover-mdp-evaluate*(1), *rover-mdp-compare*(1), *rover-mdp-policy*(1),
*rover-mdp-params*(1), *rover-mdp-simulate*(1), *rover-mdp-solve*(1),
*rover-mdp-benchmark*(1), *rover-mdp-sweep*(1), *rover-mdp-experiment*(1), *rover-mdp-calibrate*(1),
*rover-mdp-sweep-mpi*(1)
