#!/usr/bin/env python3
"""Keys of the clang-tidy cache (tests/checks/check_tidy.sh, docs/testing.md "The clang-tidy cache").

    tidy_cache.py keys ROOT BUILD SALT UNIT...

prints one line "KEY UNIT" per unit, in the order given. KEY is the SHA-256 of everything clang-tidy's verdict on
UNIT depends on:
  - SALT: the versions of clang-tidy and clang++, .clang-tidy's text and the check's own arguments (the caller
    hashes them);
  - the unit's compile command from BUILD/compile_commands.json, with the output file left out;
  - the unit as clang sees it: `clang++ -E` of that command, i.e. the unit and every header it includes, after
    macro expansion.
The paths of ROOT and BUILD are replaced by fixed names in both, so a fresh clone in another folder (or another
build folder configured alike) gets the same keys. A unit whose preprocessor run fails gets the key "-" (never
cached: clang-tidy then runs on it and reports the error).
"""

import concurrent.futures
import hashlib
import json
import os
import shlex
import subprocess
import sys


def command_args(entry):
    if "arguments" in entry:
        return list(entry["arguments"])
    return shlex.split(entry["command"])


def preprocess_args(args):
    """The compile command as a preprocessor run to stdout: -c and -o FILE dropped, the compiler replaced."""
    out = []
    skip = False
    for arg in args[1:]:
        if skip:
            skip = False
            continue
        if arg == "-o":
            skip = True
            continue
        if arg == "-c" or arg.startswith("-o"):
            continue
        out.append(arg)
    return ["clang++", "-E", "-Wno-unknown-warning-option"] + out


def normalise(data, root, build):
    # The build folder usually lies inside the root: replace it first.
    return data.replace(build.encode(), b"@BUILD@").replace(root.encode(), b"@ROOT@")


def key_of(entry, root, build, salt):
    args = command_args(entry)
    pp = preprocess_args(args)
    try:
        run = subprocess.run(pp, cwd=entry["directory"], capture_output=True, check=False)
    except OSError:
        return "-"
    if run.returncode != 0:
        return "-"
    digest = hashlib.sha256()
    digest.update(salt.encode())
    digest.update(b"\0")
    digest.update(normalise(" ".join(pp[3:]).encode(), root, build))
    digest.update(b"\0")
    digest.update(normalise(run.stdout, root, build))
    return digest.hexdigest()


def keys(root, build, salt, units):
    with open(os.path.join(build, "compile_commands.json"), encoding="utf-8") as handle:
        database = json.load(handle)
    by_file = {}
    for entry in database:
        path = entry["file"]
        if not os.path.isabs(path):
            path = os.path.normpath(os.path.join(entry["directory"], path))
        by_file.setdefault(path, entry)
    jobs = int(os.environ.get("ARAMIS_TIDY_JOBS", os.cpu_count() or 1))
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = [pool.submit(key_of, by_file[u], root, build, salt) if u in by_file else None for u in units]
        for unit, future in zip(units, futures):
            print(f"{future.result() if future else '-'} {unit}")


def main(argv):
    if len(argv) < 5 or argv[1] != "keys":
        sys.stderr.write("usage: tidy_cache.py keys ROOT BUILD SALT UNIT...\n")
        return 2
    root = os.path.realpath(argv[2])
    build = os.path.realpath(argv[3])
    keys(root, build, argv[4], argv[5:])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
