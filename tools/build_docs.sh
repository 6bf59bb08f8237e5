#!/usr/bin/env bash
# Build the documentation site strictly (every MkDocs/mkdocstrings warning is an error):
#   bash tools/build_docs.sh            -> build/docs-site/ (git-ignored)
# The API reference comes from the docstrings (mkdocstrings); the example gallery is made
# by running every docs/examples/*.py (docs/hooks/gallery.py). Needs the `docs` extra in
# the Python that runs it: PYTHON (default .venv/bin/python if present, else python3).
# SITE_DIR sets the output folder.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ -z "${PYTHON:-}" ]]; then
    if [[ -x .venv/bin/python ]]; then PYTHON=.venv/bin/python; else PYTHON=python3; fi
fi
export MPLBACKEND=Agg
export NO_MKDOCS_2_WARNING=1
if ! "$PYTHON" -c "import mkdocs, mkdocstrings, material, mkdocstrings_handlers.python" 2>/dev/null; then
    echo "build_docs: the doc tools are missing in $PYTHON; install them with" >&2
    echo "  $PYTHON -m pip install -e '.[docs]'" >&2
    exit 2
fi
"$PYTHON" -c "import dctvib" || { echo "build_docs: dctvib is not importable by $PYTHON" >&2; exit 2; }
start=$(date +%s)
"$PYTHON" -m mkdocs build --strict --clean --site-dir "${SITE_DIR:-build/docs-site}" "$@"
echo "build_docs: site in ${SITE_DIR:-build/docs-site}/ ($(( $(date +%s) - start )) s)"
