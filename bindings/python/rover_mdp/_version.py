"""Release of this Python package (the distribution "rover-mdp"); equal to the
library's project version (tests/python checks it against CMakeLists.txt)."""

__version__ = "1.2.0"
