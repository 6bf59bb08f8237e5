#!/usr/bin/env bash
# Mutation testing of the physics core (model/, presets/, excitation/, analysis/; settings
# in pyproject.toml [tool.mutmut]) with mutmut 3 and ONE worker. Run before a release; it
# takes about an hour on a 2-core machine. See CONTRIBUTING.md for the last score.
#
#   bash tools/mutation.sh [OUT_DIR]            (default OUT_DIR: build/mutation)
#
# Installs the project's dependencies and the `mutation` extra into a venv of its own,
# copies the tree to a temporary folder (mutmut writes mutants/ beside the sources, the
# work tree stays clean), runs `mutmut run --max-children 1`, and writes the summary and
# every surviving mutant's diff to OUT_DIR. Extra mutmut arguments (e.g. a subset of
# mutant names, "dctvib.excitation*") can be given in MUTMUT_ARGS.
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$(pwd)"
out="${1:-$repo/build/mutation}"
case "$out" in /*) ;; *) out="$repo/$out" ;; esac
mkdir -p "$out"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export MPLBACKEND=Agg
# one worker, one core: no BLAS / OpenMP / numba thread pools beside it
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 NUMBA_NUM_THREADS=1
echo "== venv"
python3 -m venv "$work/venv"
"$work/venv/bin/pip" install -q --upgrade pip
"$work/venv/bin/pip" install -q "$repo[test,mutation]"
# tests must import the mutated copy (mutants/src), never an installed dctvib
"$work/venv/bin/pip" uninstall -q -y dctvib
echo "== copy of the tree"
mkdir "$work/tree"
tar -C "$repo" --exclude=./.venv --exclude=./.git --exclude=./build --exclude=./mutants \
    --exclude='__pycache__' --exclude='*.egg-info' -cf - . | tar -xf - -C "$work/tree"
cd "$work/tree"
echo "== mutmut run (one worker)"
start=$(date +%s)
# shellcheck disable=SC2086
"$work/venv/bin/mutmut" run --max-children 1 ${MUTMUT_ARGS:-} </dev/null
echo "== results ($(( ($(date +%s) - start) / 60 )) min)"
"$work/venv/bin/mutmut" results --all true > "$out/all.txt" 2>&1 || true
grep -E ': survived$' "$out/all.txt" | sed -E 's/^ *//; s/: survived$//' > "$out/survivors.txt" || true
: > "$out/survivors.diff"
while read -r m; do
    "$work/venv/bin/mutmut" show "$m" >> "$out/survivors.diff" 2>&1 || true
done < "$out/survivors.txt"
python3 - "$out/all.txt" <<'PY' | tee "$out/score.txt"
import collections, re, sys
status = collections.Counter()
for line in open(sys.argv[1], encoding="utf-8"):
    m = re.match(r"\s*(\S+__mutmut_\d+): (.+)$", line)
    if m:
        status[m.group(2).strip()] += 1
killed = status.get("killed", 0) + status.get("timeout", 0)
covered = killed + status.get("survived", 0)
checked = covered + status.get("no tests", 0)
print("mutants:", dict(status))
if covered:
    print(f"killed (incl. timeouts) {killed} of {covered} with a covering test: "
          f"{100.0 * killed / covered:.1f} %; of all {checked} checked: "
          f"{100.0 * killed / checked:.1f} %")
PY
echo "== written to $out (score.txt, survivors.txt, survivors.diff, all.txt)"
