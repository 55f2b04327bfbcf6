rover-mdp-learn(1) "rover-mdp @VERSION@"

# NAME

rover-mdp-learn - learn a policy of the planetary-rover MDP and save the learner

# SYNOPSIS

*rover-mdp learn* *--out* _FILE_ [_OPTIONS_]

*rover-mdp learn* *--resume* _FILE_ *--episodes* _N_ *--out* _FILE_ [_OPTIONS_]

# DESCRIPTION

*rover-mdp learn* runs one of the learners of docs/learners.md on the model
(the built-in defaults, or *--params*) and saves the learner to *--out*. The
learner file holds the algorithm, its settings, the abstraction, the seed,
the episode count and the Q table; it is also a policy file: *evaluate*,
*compare*, *simulate* and *policy show* read its greedy policy.

The default learner is the paper's: first-visit Monte Carlo control over the
macro actions (leave or investigate on arrival), 1,000,000 episodes, 6 time
bins x 10 importance values, alpha 0.01, epsilon 0.3. *--algorithm* chooses
every-visit Monte Carlo, Q-learning, SARSA(lambda) or the hierarchical
learner; *--actions primitive* learns the four actions at every step.

Learning episode k of a learner with seed s uses the random stream (s, k),
so a run is bit-identical on every machine, and a run stopped and resumed
gives the same file as an uninterrupted one.

On a terminal a progress line shows the episodes done, the time elapsed, an
estimate of the time left and the recent mean return; *--progress* shows it
anywhere, *--quiet* nowhere.

# OPTIONS

@OPTIONS learn@

# EXIT STATUS

*0*
	The learner was saved.

*1*
	A file could not be read or written, or the library refused the settings.

*2*
	A usage error: an unknown or misspelt option (the nearest one is
	suggested), a value out of range, options that exclude each other.

*130*, *143*
	With *--checkpoint-every*, SIGINT or SIGTERM stopped the learning at the
	next episode boundary; the learner is saved in *--out*, and one line on
	standard error gives the command that continues it.

# FILES

_FILE_ of *--out*
	The learner file (JSON up to 65,536 abstract states, binary above),
	written atomically: a temporary file renamed over it.

@DOCDIR@/learners.md
	The learners' rules; formats.md describes the learner file.

# EXAMPLES

Learn the paper's policy and evaluate it:

```
rover-mdp learn --seed 1 --out learned.json
rover-mdp evaluate --policy learned.json --episodes 100000
```

Learn for ten million episodes, saving every million; after Ctrl-C, go on
from the last save:

```
rover-mdp learn --episodes 10000000 \
    --checkpoint-every 1000000 --out q.json
rover-mdp learn --resume q.json --episodes 10000000 \
    --checkpoint-every 1000000 --out q.json
```

Q-learning over the primitive actions, the battery in the abstraction:

```
rover-mdp learn --algorithm q --actions primitive \
    --abstraction time=12,battery=4 --out p.json
```

# SEE ALSO

*rover-mdp*(1), *rover-mdp-evaluate*(1), *rover-mdp-policy*(1),
*rover-mdp-experiment*(1)
