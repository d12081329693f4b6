"""The third-party Python packages a script needs: import them first, or stop with one line that
names the package and how to get it, instead of a bare ModuleNotFoundError.

    import needs
    needs.require("matplotlib", "numpy")
"""
import importlib
import os
import sys

DEBIAN = {"matplotlib": "python3-matplotlib", "numpy": "python3-numpy", "h5py": "python3-h5py",
          "paraview": "paraview"}


def require(*modules):
    for module in modules:
        try:
            importlib.import_module(module)
        except ModuleNotFoundError as e:
            top = (e.name or module).split(".")[0]
            sys.exit("%s: needs the Python package %s, which %s cannot import: apt-get install %s, or run it "
                     "with /usr/bin/python3 (the interpreter scripts/setup.sh installs it for)" % (
                         os.path.basename(sys.argv[0]), top, sys.executable, DEBIAN.get(top, top)))
