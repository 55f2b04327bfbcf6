rover-mdp-simulate(1) "rover-mdp @VERSION@"

# NAME

rover-mdp-simulate - trace one episode: states, decisions and rewards

# SYNOPSIS

*rover-mdp simulate* *--threshold* _K_ | *--policy* _FILE_ [_OPTIONS_]

# DESCRIPTION

*rover-mdp simulate* runs one day of the rover under a policy and prints
each step as it happens: the time, battery, storage, the site's importance
and difficulty, the decision and the reward. Episode *--episode* of seed
*--seed* is the same episode that evaluations with that seed run, so a
surprising return can be looked at step by step. With *--primitive* every
primitive step is printed, the investigate and leave macros included. Under
hidden difficulty (model.md, "Variants") the trace shows the indication the
rover sees, not the difficulty.

# OPTIONS

@OPTIONS simulate@

# EXIT STATUS

*0* on success, *1* when a file cannot be read or was made for another
model, *2* on a usage error.

# FILES

_FILE_ of *--policy*
	A policy, learner or solver-policy file (formats.md).

# EXAMPLES

```
rover-mdp simulate --threshold 3 --seed 7 --episode 12
rover-mdp simulate --policy learned.json --primitive --format json
```

# SEE ALSO

*rover-mdp*(1), *rover-mdp-evaluate*(1)
