#!/usr/bin/env bash
# Reproduce the paper's Table tab:core_area_metrics (ensemble size vs Loihi core
# utilization, cores, area and energy) next to nefsim's figures for the same sizes.
#
# For each ensemble size N it copies examples/cartpole_spiking_lqr.yaml with the ctrl
# ensemble's n_neurons set to N, maps it (`nefsim map --json`, for the per-block layout)
# and runs it on the loihi backend (`nefsim run --backend loihi`, for the totals, energy
# and control metrics), then prints one Markdown table.
#
#   "ens." columns: the ctrl ensemble's own compartments -- the blocks named "ctrl" or
#     "ctrl K/M" (its pieces when split), not the decoder readout blocks -- as a
#     percentage of 1024 x (the cores holding them), and the number of those cores.
#     This is what the paper counts.
#   "total" columns: nefsim's totals over every core, readouts included.
#   Energy is nefsim's energy_per_inference_uj (dynamic energy per time step from the
#     emulator's event counts and D18 Table 2 energies).
#
# A run whose pole falls exits non-zero but still writes summary.json with status
# "failed: ..."; that status is recorded in the table and the sweep goes on.
#
# usage: examples/loihi_size_table.sh [--nefsim PATH] [--out FILE] [--sizes "2 4 8"]
#                                     [--duration S]
set -euo pipefail

script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo_root=$(cd "$script_dir/.." && pwd)

nefsim="$repo_root/build/bin/nefsim"
out=""
sizes="2 4 8 16 32 64 128 256 512 1024 2048"
duration="10"
model="$repo_root/examples/cartpole_spiking_lqr.yaml"
python=/usr/bin/python3

usage() { sed -n '2,22p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }

while [[ $# -gt 0 ]]; do
  case "$1" in
    --nefsim|--out|--sizes|--duration)
      [[ $# -ge 2 ]] || { echo "loihi_size_table.sh: $1 needs a value" >&2; exit 2; } ;;&
    --nefsim) nefsim="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --sizes) sizes="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "loihi_size_table.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done

[[ -x "$nefsim" ]] || { echo "loihi_size_table.sh: nefsim binary not found: $nefsim" >&2; exit 2; }
[[ -f "$model" ]] || { echo "loihi_size_table.sh: model not found: $model" >&2; exit 2; }
[[ -x "$python" ]] || { echo "loihi_size_table.sh: $python not found" >&2; exit 2; }
for n in $sizes; do
  [[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "loihi_size_table.sh: bad size '$n'" >&2; exit 2; }
done

work=$(mktemp -d "${TMPDIR:-/tmp}/loihi_size_table.XXXXXX")
trap 'rm -rf "$work"' EXIT

start=$(date +%s.%N)
rows="$work/rows.jsonl"
: > "$rows"

for n in $sizes; do
  d="$work/n$n"
  mkdir -p "$d"
  yaml="$d/model.yaml"
  # Change only the ctrl ensemble's n_neurons (the `{name: ctrl, n_neurons: 100, ...}` line).
  sed -E "s/(\{[[:space:]]*name:[[:space:]]*ctrl,[[:space:]]*n_neurons:[[:space:]]*)[0-9]+/\1$n/" \
    "$model" > "$yaml"
  if ! grep -Eq "name:[[:space:]]*ctrl,[[:space:]]*n_neurons:[[:space:]]*$n([^0-9]|\$)" "$yaml"; then
    echo "loihi_size_table.sh: could not set n_neurons=$n in a copy of $model" >&2
    exit 1
  fi

  map_rc=0
  "$nefsim" map "$yaml" --json > "$d/map.json" 2> "$d/map.err" || map_rc=$?
  run_rc=0
  t0=$(date +%s.%N)
  "$nefsim" run "$yaml" --backend loihi --out "$d/out" --duration "$duration" \
    > "$d/run.log" 2>&1 || run_rc=$?
  t1=$(date +%s.%N)
  echo "  n_neurons $n: map rc $map_rc, run rc $run_rc, $(echo "$t1 - $t0" | bc) s" >&2

  "$python" - "$n" "$d" "$map_rc" "$run_rc" >> "$rows" <<'EOF'
import json, re, sys
n, d, map_rc, run_rc = int(sys.argv[1]), sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
row = {"n": n, "map_rc": map_rc, "run_rc": run_rc}
def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        return None
m = load(d + "/map.json")
if m is not None:
    piece = re.compile(r"ctrl( [0-9]+/[0-9]+)?")
    ens = [b for b in m.get("blocks", []) if b.get("object") == "ctrl" and piece.fullmatch(b.get("name", ""))]
    row["ens_compartments"] = sum(b["compartments"] for b in ens)
    row["ens_cores"] = len({b["core"] for b in ens})
    row["ens_blocks"] = len(ens)
    row["map_cores"] = m.get("cores")
    row["map_compartments"] = m.get("compartments")
else:
    with open(d + "/map.err", errors="replace") as f:
        row["map_error"] = f.read().strip().splitlines()[-1:] or ["no output"]
s = load(d + "/out/summary.json")
if s is not None:
    row["status"] = s.get("status", "?")
    lo = s.get("loihi", {})
    for k in ("cores", "chips", "compartments", "utilization", "area_theoretical_mm2",
              "area_experimental_mm2", "energy_per_inference_uj", "energy_total_uj"):
        row[k] = lo.get(k)
    row["steps"] = s.get("steps")
    row["iae"] = s.get("metrics", {}).get("theta", {}).get("iae")
else:
    with open(d + "/run.log", errors="replace") as f:
        tail = f.read().strip().splitlines()[-1:]
    row["status"] = "no summary (rc %d): %s" % (run_rc, tail[0] if tail else "")
print(json.dumps(row))
EOF
done

end=$(date +%s.%N)
elapsed=$(echo "$end - $start" | bc)

"$python" - "$rows" "$duration" "$elapsed" > "$work/table.md" <<'EOF'
import json, re, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
duration, elapsed = sys.argv[2], float(sys.argv[3])
# The paper's Table tab:core_area_metrics:
# neurons: (utilization %, cores, experimental area mm^2, theoretical area mm^2, energy uJ/inf)
paper = {
    2: (0.20, 1, 8.20e-4, 9.00e-4, 9.14e-3),
    4: (0.40, 1, 1.64e-3, 1.80e-3, 1.08e-2),
    8: (0.80, 1, 3.28e-3, 3.70e-3, 1.96e-2),
    16: (1.60, 1, 6.56e-3, 7.30e-3, 2.88e-2),
    32: (3.10, 1, 1.27e-2, 1.46e-2, 6.60e-2),
    64: (6.20, 1, 2.54e-2, 2.93e-2, 1.56e-1),
    128: (12.50, 1, 5.13e-2, 5.86e-2, 2.95e-1),
    256: (25.0, 1, 1.03e-1, 1.17e-1, 6.60e-1),
    512: (50.0, 1, 2.05e-1, 2.34e-1, 1.26),
    1024: (100.0, 1, 4.10e-1, 4.69e-1, 2.52),
    2048: (100.0, 2, 8.20e-1, 9.38e-1, 4.96),
}
COMP_PER_CORE, DENSITY, CORE_MM2 = 1024, 2184.0, 0.41

def f(v, fmt):
    return "—" if v is None else format(v, fmt)

def pp(n, i, fmt):
    return format(paper[n][i], fmt) if n in paper else "—"

print("Ensemble size vs Loihi resources: nefsim (loihi1 profile, cartpole_spiking_lqr.yaml, "
      "%s s simulated) next to the paper's Table tab:core_area_metrics." % duration)
print()
print("| neurons | ens. util % | paper util % | ens. cores | paper cores | total cores | total util % "
      "| theo. area mm² | paper theo. | exp. area mm² | paper exp. | energy µJ/inf | paper energy "
      "| status | θ IAE |")
print("|" + "---:|" * 13 + "---|---:|")
notes = []
failures = []
for r in rows:
    n = r["n"]
    ens_util = None
    if r.get("ens_cores"):
        ens_util = 100.0 * r["ens_compartments"] / (COMP_PER_CORE * r["ens_cores"])
    util = r.get("utilization")
    status = r.get("status", "?")
    if status.startswith("failed"):
        # Keep the table narrow: "failed at t = 1.029 s"; the full message goes below it.
        t = re.search(r"at t = ([0-9.eE+-]+) s", status)
        failures.append("n=%d: %s" % (n, status))
        status = "failed at t = %s s" % t.group(1) if t else "failed"
    status = status.replace("|", "\\|")
    if r.get("map_rc"):
        status += " (map rc %d)" % r["map_rc"]
    print("| %d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
        n, f(ens_util, ".2f"), pp(n, 0, ".2f"), f(r.get("ens_cores"), "d"), pp(n, 1, "d"),
        f(r.get("cores"), "d"), f(None if util is None else 100 * util, ".2f"),
        f(r.get("area_theoretical_mm2"), ".3e"), pp(n, 3, ".2e"),
        f(r.get("area_experimental_mm2"), ".3e"), pp(n, 2, ".2e"),
        f(r.get("energy_per_inference_uj"), ".3e"), pp(n, 4, ".3g"),
        status, f(r.get("iae"), ".4g")))
    # Consistency checks of the backend's figures.
    c, k = r.get("compartments"), r.get("cores")
    if c is None or k is None:
        notes.append("n=%d: no loihi figures in summary.json" % n)
        continue
    checks = [
        ("utilization", util, c / (COMP_PER_CORE * k)),
        ("area_theoretical_mm2", r.get("area_theoretical_mm2"), c / DENSITY),
        ("area_experimental_mm2", r.get("area_experimental_mm2"), CORE_MM2 * c / (COMP_PER_CORE * k) * k),
    ]
    for name, got, want in checks:
        if got is None or abs(got - want) > 1e-9 * max(1.0, abs(want)):
            notes.append("n=%d: %s = %s, expected %.6g" % (n, name, got, want))
    if r.get("map_cores") is not None and (r["map_cores"] != k or r.get("map_compartments") != c):
        notes.append("n=%d: `nefsim map` gives %s cores / %s compartments, the run %s / %s"
                     % (n, r["map_cores"], r.get("map_compartments"), k, c))
    if r.get("ens_compartments") is not None and r["ens_compartments"] != n:
        notes.append("n=%d: ctrl blocks hold %d compartments" % (n, r["ens_compartments"]))
    e = r.get("energy_per_inference_uj")
    if e is None or not (e > 0) or e != e:
        notes.append("n=%d: energy_per_inference_uj = %s" % (n, e))
print()
if failures:
    print("Failed runs: " + "; ".join(f.replace("|", "\\|") for f in failures) + ".")
    print()
print("Checks (utilization = compartments / (1024 × cores), theoretical area = compartments / 2184, "
      "experimental area = 0.41 mm² × utilization × cores): " + ("all pass." if not notes else "; ".join(notes) + "."))
print()
print("Sweep time: %.1f s for %d sizes." % (elapsed, len(rows)))
EOF

cat "$work/table.md"
if [[ -n "$out" ]]; then
  cp "$work/table.md" "$out.tmp"
  mv "$out.tmp" "$out"
fi
