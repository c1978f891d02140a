#!/usr/bin/env bash
# Installs hpsim into a temporary prefix and runs a model with the installed Python package:
# it must come from the prefix's dist-packages and find the installed library through its
# RPATH, with nothing of the build tree on the path.
# Usage: test_installed_package.sh BUILD_DIR INSTALL_SUBDIR
set -euo pipefail
build="$1"
package_dir="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cd "$work"
PYTHONPATH="$work/prefix/$package_dir" /usr/bin/python3 - "$work/prefix" <<'PYTHON'
import sys
import hpsim

prefix = sys.argv[1]
assert hpsim.__file__.startswith(prefix), hpsim.__file__
assert hpsim._hpsim.__file__.startswith(prefix), hpsim._hpsim.__file__
model = hpsim.load(prefix + "/share/hpsim/models/basics/mass_spring_damper.yaml")
result = model.run()
assert len(result) > 1 and result.time[-1] == model.settings["t_end"]
print("installed package OK:", hpsim.__file__, len(result), "rows")
PYTHON
