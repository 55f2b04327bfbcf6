rover-mdp-policy(1) "rover-mdp @VERSION@"

# NAME

rover-mdp-policy - inspect policy and learner files

# SYNOPSIS

*rover-mdp policy show* _FILE_ [_OPTIONS_]

# DESCRIPTION

*rover-mdp policy show* prints what a file decides: for a tabular policy or
a learner, the action of every abstract state (time bin x importance) and the
threshold of each time bin; for a threshold policy its threshold; for a
solver policy its action set, its grid and the certified upper bound of its
solve. A file made for another model is
refused unless *--allow-model-mismatch* is given.

# OPTIONS

## policy show

@OPTIONS policy show@

# EXIT STATUS

*0* on success, *1* when the file cannot be read or is invalid, *2* on a
usage error.

# FILES

_FILE_
	A policy, learner or solver-policy file (formats.md).

# EXAMPLES

```
rover-mdp policy show learned.json
rover-mdp policy show learned.json --format json
```

# SEE ALSO

*rover-mdp*(1), *rover-mdp-learn*(1), *rover-mdp-solve*(1)
