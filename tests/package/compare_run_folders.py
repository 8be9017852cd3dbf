"""Compares two run folders: summary.json apart from what depends on the process (timings,
memory, CPU figures) and the model's path, and probes/*.csv and tuning/*.csv byte for byte.
Usage: compare_run_folders.py DIR_A DIR_B; exit code 1 with the differences listed."""

import json
import pathlib
import sys

IGNORED = {"model", "build_seconds", "run_seconds", "real_time_factor", "peak_rss_mib", "cpu"}


def summary(folder):
    s = json.loads((folder / "summary.json").read_text())
    for key in IGNORED:
        s.pop(key, None)
    for decoder in s.get("decoders", {}).values():
        decoder.pop("seconds", None)
    return s


def differences(a, b, path=""):
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(a.keys() | b.keys()):
            if key not in a or key not in b:
                yield f"{path}{key}: only in {'the second' if key in b else 'the first'}"
            else:
                yield from differences(a[key], b[key], f"{path}{key}.")
    elif a != b:
        yield f"{path.rstrip('.')}: {json.dumps(a)[:80]} != {json.dumps(b)[:80]}"


def main(a, b):
    problems = list(differences(summary(a), summary(b)))
    for sub in ("probes", "tuning"):
        names = sorted({p.name for d in (a, b) for p in (d / sub).glob("*.csv")})
        if not names:
            problems.append(f"{sub}/: no CSV files")
        for name in names:
            fa, fb = a / sub / name, b / sub / name
            if not (fa.exists() and fb.exists()) or fa.read_bytes() != fb.read_bytes():
                problems.append(f"{sub}/{name} differs")
    for p in problems:
        print(p)
    print(f"{a} and {b}: " + ("the same" if not problems else f"{len(problems)} differences"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(*map(pathlib.Path, sys.argv[1:3])))
