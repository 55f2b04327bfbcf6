rover-mdp-params(1) "rover-mdp @VERSION@"

# NAME

rover-mdp-params - show or validate model parameter files

# SYNOPSIS

*rover-mdp params show* [_FILE_] [_OPTIONS_]

*rover-mdp params validate* _FILE_

# DESCRIPTION

*rover-mdp params show* prints the parameters as a parameter file: the
built-in defaults, or FILE's with the defaults for those it does not name.
*rover-mdp params validate* checks a file: each
value finite, in its range, an integer where the parameter is one, and the
rules between parameters. A policy, learner, solver-policy or sweep file is
named as such.

# OPTIONS

## params show

@OPTIONS params show@

## params validate

@OPTIONS params validate@

# EXIT STATUS

*0* when the file is valid (or was shown), *1* when it cannot be read or is
invalid, *2* on a usage error.

# FILES

_FILE_
	A parameter file (JSON, format rover-mdp/params; formats.md, model.md).

# EXAMPLES

```
rover-mdp params show > defaults.json
rover-mdp params validate my-params.json
```

# SEE ALSO

*rover-mdp*(1)
