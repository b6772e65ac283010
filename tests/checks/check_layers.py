#!/usr/bin/env python3
"""Layer-graph check (ctest "layers", label "checks"); docs/architecture.md "Layer targets".

    check_layers.py REPO_ROOT BUILD_DIR

1. The graph the build generated (BUILD_DIR/aramis-layers.txt, from each layer target's link libraries) equals the
   table of docs/architecture.md "Layer targets", edge for edge.
2. The graph has no cycle and no edge that another path implies (so removing any link takes headers away).
3. Each layer's compile commands (compile_commands.json) reach the public headers of exactly the layers it may use:
   itself and the closure of its edges. A header of any other layer is not on its include path.
4. The compiler agrees: for every layer, preprocessing an include of a layer it may not use fails, and one of a
   layer it uses succeeds, with that layer's own flags.
Each violation is printed with the layer, the file or the edge.
"""
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile

SECTION = "## Layer targets"
ROW = re.compile(r"^\|\s*`aramis::([a-z_]+)`\s*\|\s*([^|]*?)\s*\|")
TARGET_DIR = re.compile(r"CMakeFiles/aramis_([a-z_]+)\.dir/")


def fail(errors, text):
    errors.append(text)


def documented_graph(root, errors):
    path = os.path.join(root, "docs", "architecture.md")
    graph, inside = {}, False
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            if line.startswith("## "):
                inside = line.strip() == SECTION
                continue
            match = ROW.match(line) if inside else None
            if not match:
                continue
            uses = [u.strip(" `") for u in match.group(2).split(",")]
            graph[match.group(1)] = {u.removeprefix("aramis::") for u in uses if u and u not in ("-", "—")}
    if not graph:
        fail(errors, f"{path}: no table rows `aramis::LAYER` | uses | under '{SECTION}'")
    return graph


def built_graph(build, errors):
    path = os.path.join(build, "aramis-layers.txt")
    graph = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            name, _, uses = line.partition(":")
            graph[name.strip()] = {u.removeprefix("aramis_") for u in uses.split()}
    if not graph:
        fail(errors, f"{path}: empty")
    return graph


def closure(graph, name, seen=None):
    seen = set() if seen is None else seen
    for dep in graph.get(name, ()):
        if dep not in seen:
            seen.add(dep)
            closure(graph, dep, seen)
    return seen


def check_shape(graph, errors):
    for name in graph:
        if name in closure(graph, name):
            fail(errors, f"layer {name}: part of a cycle")
        for dep in graph[name]:
            others = set().union(*(closure(graph, o) | {o} for o in graph[name] - {dep})) if len(graph[name]) > 1 else set()
            if dep in others:
                fail(errors, f"edge {name} -> {dep}: implied by another path (list only the reduced graph)")


def layer_flags(build):
    with open(os.path.join(build, "compile_commands.json"), encoding="utf-8") as f:
        commands = json.load(f)
    flags = {}
    for entry in commands:
        args = entry.get("arguments") or shlex.split(entry["command"])
        match = TARGET_DIR.search(entry.get("output", "") or " ".join(args))
        if match and match.group(1) not in flags:
            flags[match.group(1)] = (entry["directory"], args)
    return flags


def include_dirs(args):
    dirs, i = [], 0
    while i < len(args):
        a = args[i]
        for opt in ("-I", "-isystem", "-iquote"):
            if a == opt and i + 1 < len(args):
                dirs.append(args[i + 1])
                i += 1
            elif a.startswith(opt) and a != opt and opt == "-I":
                dirs.append(a[2:])
        i += 1
    return dirs


def visible_layers(directory, args, layers):
    seen = set()
    for d in include_dirs(args):
        d = os.path.join(directory, d)
        for name in layers:
            if os.path.isdir(os.path.join(d, "aramis", name)):
                seen.add(name)
    return seen


def first_header(root, name):
    folder = os.path.join(root, "include", "aramis", name)
    headers = sorted(h for h in os.listdir(folder) if h.endswith(".hpp")) if os.path.isdir(folder) else []
    return f"aramis/{name}/{headers[0]}" if headers else None


def preprocesses(directory, args, header):
    compiler = args[0]
    keep, i = [], 1
    while i < len(args):
        a = args[i]
        if a in ("-o", "-c", "-MF", "-MT", "-MQ"):
            i += 2
            continue
        if a in ("-MD", "-MMD") or a.endswith((".cpp", ".cxx", ".cc")):
            i += 1
            continue
        keep.append(a)
        i += 1
    with tempfile.NamedTemporaryFile("w", suffix=".cpp", delete=False) as probe:
        probe.write(f'#include "{header}"\n')
    try:
        run = subprocess.run([compiler, *keep, "-E", "-o", os.devnull, probe.name], cwd=directory,
                             capture_output=True, text=True, check=False)
    finally:
        os.unlink(probe.name)
    return run.returncode == 0, run.stderr.strip().splitlines()[:1]


def check_includes(root, build, graph, errors):
    flags = layer_flags(build)
    public = [n for n in graph if os.path.isdir(os.path.join(root, "include", "aramis", n))]
    for name in graph:
        if name not in flags:
            if os.path.isdir(os.path.join(root, "src", name)) and any(
                    f.endswith(".cpp") for f in os.listdir(os.path.join(root, "src", name))):
                fail(errors, f"layer {name}: no compile command in compile_commands.json")
            continue
        directory, args = flags[name]
        allowed = closure(graph, name) | {name}
        seen = visible_layers(directory, args, public)
        for extra in sorted(seen - allowed):
            fail(errors, f"layer {name}: the headers of {extra} are on its include path, but it may not use {extra}")
        for missing in sorted((allowed & set(public)) - seen):
            fail(errors, f"layer {name}: the headers of {missing}, which it uses, are not on its include path")
        forbidden = [n for n in public if n not in allowed]
        for other in forbidden[:1] + sorted(allowed - {name})[:1]:
            header = first_header(root, other)
            if header is None:
                continue
            ok, why = preprocesses(directory, args, header)
            if ok and other in forbidden:
                fail(errors, f"layer {name}: #include \"{header}\" compiles with its flags, but it may not use {other}")
            if not ok and other not in forbidden:
                fail(errors, f"layer {name}: #include \"{header}\" fails with its flags: {' '.join(why)}")


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: check_layers.py REPO_ROOT BUILD_DIR")
    root, build = sys.argv[1], sys.argv[2]
    errors = []
    docs, built = documented_graph(root, errors), built_graph(build, errors)
    for name in sorted(set(docs) | set(built)):
        if name not in built:
            fail(errors, f"docs/architecture.md lists layer {name}; the build has no target aramis_{name}")
        elif name not in docs:
            fail(errors, f"the build has layer target aramis_{name}; docs/architecture.md '{SECTION}' lacks it")
        else:
            for dep in sorted(built[name] - docs[name]):
                fail(errors, f"edge {name} -> {dep}: linked by the build, not in docs/architecture.md")
            for dep in sorted(docs[name] - built[name]):
                fail(errors, f"edge {name} -> {dep}: in docs/architecture.md, not linked by the build")
    check_shape(built, errors)
    check_includes(root, build, built, errors)
    for e in errors:
        print(f"layers: {e}", file=sys.stderr)
    if errors:
        sys.exit(1)
    edges = sum(len(v) for v in built.values())
    print(f"layers: {len(built)} layer targets, {edges} edges, as documented; each sees only what it may use")


if __name__ == "__main__":
    main()
