#!/usr/bin/env python3
"""The layering check (docs/development.md, "Layout"): a layer may include only its own headers and
those of the layers added before it by the root CMakeLists.txt. Reads that order from the
`foreach(layer ...)` line, scans every `#include "listereo/<layer>/..."` (or <...>) in include/ and
src/ (src/tools, configured last, may include any layer) and exits 1 naming each include of a later
layer and each cycle between layers. Run by ctest (layers)."""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]listereo/([A-Za-z0-9_]+)/[^>"]+[>"]', re.M)
SOURCE = (".h", ".hpp", ".cpp", ".cc")


def layer_order():
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        found = re.search(r"^\s*foreach\s*\(\s*layer\s+([^)]*)\)", f.read(), re.M)
    if not found:
        sys.exit("check_layers: no `foreach(layer ...)` line in CMakeLists.txt")
    return found.group(1).split()


def owner(rel):
    """The layer a file belongs to (its first folder below include/listereo or src), or None for src/tools."""
    parts = rel.split(os.sep)
    folder = parts[2] if parts[0] == "include" else parts[1]
    if parts[0] == "src" and folder == "tools":
        return None
    return folder


def main():
    order = layer_order()
    rank = {layer: i for i, layer in enumerate(order)}
    failures = []
    edges = {}  # (from layer, to layer) -> first file and include that makes it
    for top in (os.path.join("include", "listereo"), "src"):
        for folder, _, files in os.walk(os.path.join(ROOT, top)):
            for name in sorted(files):
                if not name.endswith(SOURCE):
                    continue
                rel = os.path.relpath(os.path.join(folder, name), ROOT)
                if rel.count(os.sep) < (3 if rel.startswith("include") else 2):
                    failures.append("%s: in no layer's folder" % rel)
                    continue
                layer = owner(rel)
                if layer is not None and layer not in rank:
                    failures.append("%s: folder %s is not a layer of CMakeLists.txt's foreach(layer %s)"
                                    % (rel, layer, " ".join(order)))
                    continue
                with open(os.path.join(ROOT, rel), errors="replace") as f:
                    text = f.read()
                for m in INCLUDE.finditer(text):
                    used = m.group(1)
                    line = text.count("\n", 0, m.start()) + 1
                    include = m.group(0).strip()
                    if used not in rank:
                        # Generated headers (listereo/FusionStats.h) have no layer folder; anything else is a typo.
                        failures.append("%s:%d: %s names no layer" % (rel, line, include))
                    elif layer is not None and used != layer:
                        edges.setdefault((layer, used), "%s:%d: %s" % (rel, line, include))
                        if rank[used] > rank[layer]:
                            failures.append("%s:%d: %s: layer %s includes %s, which comes after it"
                                            % (rel, line, include, layer, used))
    # A cycle needs an include of a later layer, so it is named above; say which layers it joins.
    graph = {}
    for a, b in edges:
        graph.setdefault(a, set()).add(b)

    def reaches(start, goal, seen):
        for nxt in graph.get(start, ()):
            if nxt == goal or (nxt not in seen and not seen.add(nxt) and reaches(nxt, goal, seen)):
                return True
        return False

    for a, b in sorted(edges):
        if rank.get(b, -1) > rank[a] and reaches(b, a, set()):
            failures.append("cycle between layers %s and %s (%s)" % (a, b, edges[(a, b)]))
    for f in failures:
        print(f)
    if failures:
        print("check_layers: %d problem(s); the order is %s" % (len(failures), " ".join(order)))
        return 1
    print("check_layers: %d layer dependencies, all on earlier layers (%s)" % (len(edges), " ".join(order)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
