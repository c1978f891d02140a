#!/usr/bin/python3
"""Checks the layering of hpsim's sources (docs/architecture.md).

Every `#include "..."` of the library's layers must point to the layer itself or to a layer
below it, as ALLOWED says; SUNDIALS headers belong to solvers/ alone (and to the tests and
benchmarks that compare against hand-coded SUNDIALS programs). It also checks that the
CMake targets of CMakeLists.txt (`hpsim_layer(NAME ... LAYERS ...)`) link the same layers
as ALLOWED, so the two rules cannot drift apart.

Usage: tests/check_layers.py [SOURCE_DIR]   (exit 1 and one line per fault when broken)
"""
import os
import re
import sys

# Layer -> the layers its code may include (itself included), lowest first.
ALLOWED = {
    "core": ["core"],
    "numerics": ["core", "numerics"],
    "netlist": ["core", "netlist"],
    "assembly": ["core", "assembly"],
    "io": ["core", "numerics", "io"],
    "analysis": ["core", "io", "analysis"],
    "components": ["core", "numerics", "io", "components"],
    "solvers": ["core", "numerics", "assembly", "solvers"],
    "study": ["core", "numerics", "netlist", "assembly", "io", "analysis", "solvers", "study"],
    "cli": ["core", "numerics", "netlist", "assembly", "io", "analysis", "solvers", "study",
            "cli"],
    # The Python package: the CLI's peer, over the same layers.
    "python": ["core", "numerics", "netlist", "assembly", "io", "analysis", "solvers", "study",
               "python"],
}
# Where each layer's files are: the longest matching prefix wins.
FOLDERS = {
    "framework/core/": "core",
    "framework/numerics/": "numerics",
    "framework/netlist/": "netlist",
    "framework/assembly/": "assembly",
    "framework/io/": "io",
    "framework/analysis/": "analysis",
    "components/": "components",
    "solvers/": "solvers",
    "study/": "study",
    "cli/": "cli",
    "python/": "python",
}
# Folders that may use SUNDIALS directly besides solvers/.
SUNDIALS_ALLOWED = ("solvers/", "tests/", "bench/")
SUNDIALS_HEADERS = re.compile(
    r"#include\s*<(ida|idas|kinsol|cvode|cvodes|arkode|sundials|nvector|sunmatrix|sunlinsol|"
    r"sunnonlinsol|sunmemory)/")
LOCAL_INCLUDE = re.compile(r'#include\s*"([^"]+)"')
SOURCE_SUFFIXES = (".cpp", ".hpp", ".h")


def layer_of(path):
    best = None
    for folder, layer in FOLDERS.items():
        if path.startswith(folder) and (best is None or len(folder) > len(best[0])):
            best = (folder, layer)
    return best[1] if best else None


def source_files(root):
    for folder in ["framework", "components", "solvers", "study", "cli", "python", "tests",
                   "bench"]:
        for directory, _, names in os.walk(os.path.join(root, folder)):
            for name in sorted(names):
                if name.endswith(SOURCE_SUFFIXES):
                    full = os.path.join(directory, name)
                    yield os.path.relpath(full, root).replace(os.sep, "/")


def include_faults(root):
    faults = []
    for path in source_files(root):
        layer = layer_of(path)
        if path.startswith("framework/") and layer is None:
            faults.append(f"{path}: not in a layer's folder (framework/<layer>/, "
                          f"one of {', '.join(sorted(f for f in FOLDERS if f.startswith('framework')))})")
        with open(os.path.join(root, path), encoding="utf-8") as text:
            for number, line in enumerate(text, start=1):
                if SUNDIALS_HEADERS.match(line.strip()) and not path.startswith(SUNDIALS_ALLOWED):
                    faults.append(f"{path}:{number}: includes a SUNDIALS header "
                                  f"({line.strip()}); only solvers/ may")
                found = LOCAL_INCLUDE.match(line.strip())
                if not found or layer is None:
                    continue
                target = found.group(1)
                target_layer = layer_of(target)
                if target_layer is None or target_layer in ALLOWED[layer]:
                    continue
                direction = "up" if layer in ALLOWED[target_layer] else "sideways"
                faults.append(f"{path}:{number}: includes {target} ({target_layer}), which "
                              f"points {direction}: layer {layer} may include "
                              f"{', '.join(ALLOWED[layer])} only")
    return faults


def cmake_faults(root):
    path = os.path.join(root, "CMakeLists.txt")
    with open(path, encoding="utf-8") as text:
        cmake = text.read()
    faults = []
    declared = {}
    for call in re.finditer(r"hpsim_layer\((\w+)([^)]*)\)", cmake):
        name, arguments = call.group(1), call.group(2).split()
        links = []
        if "LAYERS" in arguments:
            for word in arguments[arguments.index("LAYERS") + 1:]:
                if word.isupper():
                    break
                links.append(word)
        declared[name] = links
    for layer, allowed in ALLOWED.items():
        if layer in ("cli", "python"):
            continue
        if layer not in declared:
            faults.append(f"CMakeLists.txt: no hpsim_layer({layer} ...) target")
            continue
        expected = sorted(set(allowed) - {layer})
        if sorted(declared[layer]) != expected:
            faults.append(f"CMakeLists.txt: hpsim_{layer} links {', '.join(declared[layer]) or 'no layer'}; "
                          f"the rule says {', '.join(expected) or 'none'}")
    return faults


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    faults = include_faults(root) + cmake_faults(root)
    for fault in faults:
        print(fault)
    if faults:
        print(f"{len(faults)} layering fault(s); the rule is in docs/architecture.md")
        return 1
    print("layers: every include points down or within its layer")
    return 0


if __name__ == "__main__":
    sys.exit(main())
