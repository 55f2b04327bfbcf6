rover-mdp-calibrate(1) "rover-mdp @VERSION@"

# NAME

rover-mdp-calibrate - fit the model's parameters to the paper's Table 2

# SYNOPSIS

*rover-mdp calibrate* [_OPTIONS_]

# DESCRIPTION

*rover-mdp calibrate* searches the parameters named by *--free* for the set
whose threshold policies' means come nearest to the paper's Table 2, with
the requirement that the time-varying policy of *--room-thresholds* beats
every constant threshold by *--room-min*. It prints the best set found and,
with *--out*, writes it as a parameter file. It exists only in builds that
have calibrate.cpp.

# OPTIONS

@OPTIONS calibrate@

# EXIT STATUS

*0* on success, *1* when a file cannot be read or written, *2* on a usage
error.

# FILES

_FILE_ of *--out*
	The fitted parameter file (formats.md), written atomically.

@DOCDIR@/calibration
	How the defaults were calibrated.

# EXAMPLES

```
rover-mdp calibrate --iterations 200 --out fitted.json
```

# SEE ALSO

*rover-mdp*(1), *rover-mdp-thresholds*(1), *rover-mdp-params*(1)
