#!/usr/bin/python3
"""Which translation units clang-tidy has passed, by content, so that CI lints only the others.

clang-tidy takes 12-24 s a file here (it matches its checks over all of Eigen's headers), about
15 minutes for the tree on 2 cores: more than CI's budget leaves. Its verdict on a file depends
only on the file, the project headers it includes, .clang-tidy and clang-tidy's version, so a
key over those names a verdict that cannot go stale: `./dev.sh lint` records the key of every
file it passed in .ci/lint-clean.txt (committed), and `./dev.sh lint-changed` (in CI) lints the
files whose key is not there: the ones changed, or including a changed header, since.

    lint_cache.py pending BUILD_DIR      files of BUILD_DIR/compile_commands.json not recorded
    lint_cache.py record BUILD_DIR [F..] record files F (default: all) as passed
"""

import hashlib
import json
import os
import shlex
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RECORD = os.path.join(ROOT, ".ci", "lint-clean.txt")


def sha(data):
    return hashlib.sha256(data).hexdigest()


def file_sha(path):
    with open(path, "rb") as f:
        return sha(f.read())


def commands(build_dir):
    with open(os.path.join(build_dir, "compile_commands.json")) as f:
        return {os.path.realpath(e["file"]): e for e in json.load(f)}


def project_headers(entry):
    """The project's own files the translation unit includes (g++ -MM leaves out the system
    headers: Eigen, GoogleTest, the standard library)."""
    args = shlex.split(entry["command"])
    out = []
    skip = False
    for a in args:
        if skip:
            skip = False
            continue
        if a == "-o":
            skip = True
            continue
        if a == "-c":
            continue
        out.append(a)
    deps = subprocess.run(out + ["-MM"], cwd=entry["directory"], check=True,
                          capture_output=True, text=True).stdout
    paths = deps.replace("\\\n", " ").split(":", 1)[1].split()
    return sorted({os.path.relpath(os.path.realpath(os.path.join(entry["directory"], p)), ROOT)
                   for p in paths})


def tool_stamp():
    version = subprocess.run(["clang-tidy", "--version"], check=True, capture_output=True,
                             text=True).stdout
    return version + file_sha(os.path.join(ROOT, ".clang-tidy"))


def key(entry, stamp):
    parts = [stamp, os.path.relpath(os.path.realpath(entry["file"]), ROOT)]
    for rel in project_headers(entry):
        parts.append(rel + " " + file_sha(os.path.join(ROOT, rel)))
    return sha("\n".join(parts).encode())


def keys(entries):
    stamp = tool_stamp()
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        return dict(zip((e["file"] for e in entries), pool.map(lambda e: key(e, stamp), entries)))


def recorded():
    if not os.path.exists(RECORD):
        return {}
    with open(RECORD) as f:
        return dict(line.split(" ", 1)[::-1] for line in f.read().splitlines() if line)


def main(argv):
    if len(argv) < 3 or argv[1] not in ("pending", "record"):
        sys.exit(__doc__)
    entries = commands(argv[2])
    if argv[1] == "pending":
        done = set(recorded().values())
        for path, k in keys(list(entries.values())).items():
            if k not in done:
                print(path)
        return
    chosen = [entries[os.path.realpath(f)] for f in argv[3:]] if argv[3:] else entries.values()
    passed = recorded()  # relative path -> key
    for path, k in keys(list(chosen)).items():
        passed[os.path.relpath(os.path.realpath(path), ROOT)] = k
    live = {os.path.relpath(p, ROOT) for p in entries}
    with open(RECORD, "w") as f:
        for rel in sorted(passed):
            if rel in live:
                f.write(f"{passed[rel]} {rel}\n")


if __name__ == "__main__":
    main(sys.argv)
