"""MkDocs hook: the example gallery.

Every ``docs/examples/*.py`` is run (a subprocess with this Python, in a temporary folder,
``MPLBACKEND=Agg``) at build time; its page ``gallery/<name>.md`` shows the docstring, the
source, what it printed, and every file it writes (the docstring's ``Writes:`` line):
figures inline, CSV files as a table and a download. A failing example, or one that does not
write what its ``Writes:`` line says, fails the build.

``tests/test_docs_examples.py`` runs the same examples with the same rules
(:func:`parse_example`, :func:`run_example`).
"""

from __future__ import annotations

import ast
import html
import os
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1]
EXAMPLES = DOCS / "examples"
TIMEOUT_S = 300


@dataclass(frozen=True)
class Example:
    """One gallery script: its file, title, description (Markdown) and declared outputs."""

    path: Path
    title: str
    description: str
    writes: tuple[str, ...]

    @property
    def name(self) -> str:
        return self.path.stem


def parse_example(path: Path) -> Example:
    """Title (first docstring line), description and the ``Writes:`` file names."""
    doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8"))) or ""
    lines = doc.strip().splitlines()
    if not lines:
        raise ValueError(f"{path.name}: the example has no docstring")
    title = lines[0].strip().rstrip(".")
    writes: tuple[str, ...] = ()
    body = []
    for line in lines[1:]:
        if line.strip().startswith("Writes:"):
            writes = tuple(w.strip() for w in line.split(":", 1)[1].split(",") if w.strip())
        else:
            body.append(line)
    if not writes:
        raise ValueError(f"{path.name}: the docstring has no 'Writes: FILE, ...' line")
    return Example(path, title, "\n".join(body).strip(), writes)


def examples() -> list[Example]:
    """Every gallery example, in file-name order."""
    return [parse_example(p) for p in sorted(EXAMPLES.glob("*.py"))]


def run_example(example: Example, workdir: Path, timeout: float = TIMEOUT_S):
    """Run ``example`` in ``workdir``; return (stdout, seconds). Raises RuntimeError when it
    fails or does not write a declared file."""
    env = dict(os.environ, MPLBACKEND="Agg")
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, str(example.path)], cwd=workdir, env=env,
                          capture_output=True, text=True, timeout=timeout)
    seconds = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"example {example.path.name} exited {proc.returncode}:\n"
                           f"{proc.stdout}\n{proc.stderr}")
    missing = [w for w in example.writes
               if not (workdir / w).is_file() or (workdir / w).stat().st_size == 0]
    if missing:
        raise RuntimeError(f"example {example.path.name} did not write {missing}")
    return proc.stdout, seconds


def _csv_table(path: Path, max_rows: int = 12) -> str:
    import csv

    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        return ""
    head, body = rows[0], rows[1:]
    shown = body[:max_rows]

    def fmt(cell: str) -> str:
        try:
            x = float(cell)
        except ValueError:
            return html.escape(cell)
        return html.escape(f"{x:.4g}") if cell.strip() not in ("", "nan") else cell

    out = ["| " + " | ".join(html.escape(h) for h in head) + " |",
           "|" + "---|" * len(head)]
    out += ["| " + " | ".join(fmt(c) for c in r) + " |" for r in shown]
    if len(body) > max_rows:
        out.append(f"\n*First {max_rows} of {len(body)} rows.*")
    return "\n".join(out)


def _page(example: Example, stdout: str, seconds: float) -> str:
    source = example.path.read_text(encoding="utf-8")
    parts = [f"# {example.title}", "", example.description, "",
             f"Source: [`{example.path.name}`]({example.path.name}) "
             f"(ran in {seconds:.1f} s when this page was built; "
             "`tests/test_docs_examples.py` runs it in CI).", "",
             "```python", source.rstrip(), "```", ""]
    if stdout.strip():
        parts += ["## Output", "", "```text", stdout.rstrip(), "```", ""]
    for w in example.writes:
        suffix = Path(w).suffix.lower()
        if suffix in (".png", ".svg"):
            parts += [f"## `{w}`", "", f"![{w}]({example.name}/{w})", ""]
        elif suffix == ".csv":
            parts += [f"## `{w}`", "", _csv_table(Path(_OUTPUT_ROOT) / example.name / w), "",
                      f"[Download `{w}`]({example.name}/{w})", ""]
        else:
            parts += [f"## `{w}`", "", f"[Download `{w}`]({example.name}/{w})", ""]
    return "\n".join(parts)


# --- MkDocs hook events ---------------------------------------------------------------

_OUTPUT_ROOT = ""
_RESULTS: dict[str, tuple[str, float]] = {}
_TMP: tempfile.TemporaryDirectory | None = None


def on_config(config, **kwargs):
    """Run the examples once per build and put their pages into the nav."""
    global _OUTPUT_ROOT, _TMP
    from mkdocs.exceptions import PluginError

    _TMP = tempfile.TemporaryDirectory(prefix="dctvib-gallery-")
    _OUTPUT_ROOT = _TMP.name
    _RESULTS.clear()
    found = examples()
    for ex in found:
        work = Path(_OUTPUT_ROOT) / ex.name
        work.mkdir()
        try:
            _RESULTS[ex.name] = run_example(ex, work)
        except (RuntimeError, subprocess.TimeoutExpired) as exc:
            raise PluginError(str(exc)) from None
        print(f"gallery: {ex.path.name} ran in {_RESULTS[ex.name][1]:.1f} s", file=sys.stderr)
    pages = [{"Overview": "gallery/index.md"}] + [
        {ex.title: f"gallery/{ex.name}.md"} for ex in found]
    for i, item in enumerate(config["nav"]):
        if isinstance(item, dict) and "Example gallery" in item:
            config["nav"][i] = {"Example gallery": pages}
    return config


def on_files(files, config, **kwargs):
    """Add the generated gallery pages, the example sources and their outputs."""
    from mkdocs.structure.files import File

    found = examples()
    index = ["# Example gallery", "",
             "Short scripts, each producing a figure or a table. Every one runs when the "
             "documentation is built (the pages below show what it printed and wrote) "
             "and in CI (`tests/test_docs_examples.py`). Run one yourself with "
             "`python docs/examples/NAME.py` in any folder: it writes its files there.", "",
             "| Example | What it shows | Writes |", "|---|---|---|"]
    for ex in found:
        stdout, seconds = _RESULTS[ex.name]
        first = ex.description.split("\n\n")[0].replace("\n", " ")
        index.append(f"| [{ex.title}]({ex.name}.md) | {first} | "
                     + ", ".join(f"`{w}`" for w in ex.writes) + " |")
        files.append(File.generated(config, f"gallery/{ex.name}.md",
                                    content=_page(ex, stdout, seconds)))
        files.append(File.generated(config, f"gallery/{ex.path.name}",
                                    abs_src_path=str(ex.path)))
        for w in ex.writes:
            files.append(File.generated(config, f"gallery/{ex.name}/{w}",
                                        abs_src_path=str(Path(_OUTPUT_ROOT) / ex.name / w)))
    files.append(File.generated(config, "gallery/index.md", content="\n".join(index) + "\n"))
    # the sources under docs/examples/ are served from gallery/ instead
    for f in list(files):
        if f.src_uri.startswith("examples/"):
            files.remove(f)
    return files


def on_post_build(config, **kwargs):
    global _TMP
    if _TMP is not None:
        _TMP.cleanup()
        _TMP = None
