"""Only for the bundling option; everything else is in pyproject.toml.

ROVER_MDP_BUNDLE_LIBRARY=/path/to/librover-mdp.so.1 at build time copies that
library into the package (rover_mdp/_libs/), where rover_mdp looks for it
right after ROVER_MDP_LIBRARY: the installed package then works without the
system library (docs/python.md).
"""

import os
import shutil

from setuptools import setup
from setuptools.command.build_py import build_py


class BuildPyBundling(build_py):
    def run(self):
        super().run()
        lib = os.environ.get("ROVER_MDP_BUNDLE_LIBRARY")
        if lib:
            if not os.path.isfile(lib):
                raise SystemExit(f"ROVER_MDP_BUNDLE_LIBRARY={lib}: no such file")
            dest = os.path.join(self.build_lib, "rover_mdp", "_libs")
            os.makedirs(dest, exist_ok=True)
            shutil.copy2(lib, os.path.join(dest, "librover-mdp.so.1"))


setup(cmdclass={"build_py": BuildPyBundling})
