"""Carry verdicts over to a new mutation run's survivors.

    python tools/mutation_judge.py NEW_SURVIVORS.diff JUDGED [JUDGED ...] > OUT.diff

NEW_SURVIVORS.diff: ``mutmut show`` of every survivor (tools/mutation.sh writes it).
JUDGED: earlier verdicts, either a survivors file in the output format of this script
(blocks ``## NAME`` / ``# verdict: ...`` / the changed lines) or a Markdown table with
rows ``| FULL_NAME | verdict |`` or ``| FULL_NAME | `- old` / `+ new` | verdict |``. A
survivor gets the verdict of a judged mutant of the same function (module included) with the
same changed lines (whitespace aside; mutant numbers shift when the source changes); a table
row without its changed lines matches by the full name only, which is right only while the
function is unchanged (so tools/mutation.sh carries over from the survivors files alone,
which record the lines). The rest are marked ``# verdict: NOT JUDGED``. A tally
goes to stderr: equivalent (verdicts starting "equivalent" or "not meaningful"), judged
but not equivalent (open), not judged.
"""

from __future__ import annotations

import re
import sys
from collections import Counter


def _norm(line: str) -> str:
    return line[0] + " " + re.sub(r"\s+", " ", line[1:]).strip()


def _blocks(text: str):
    """(name, verdict or None, normalised changed lines) per block ``## name``."""
    text = re.sub(r"^# (\S+__mutmut_\d+)(: [\w ]+)?$", r"## \1", text, flags=re.M)
    out, name, verdict, lines = [], None, None, []
    for line in text.splitlines():
        if line.startswith("## "):
            if name:
                out.append((name, verdict, tuple(lines)))
            name, verdict, lines = line[3:].strip(), None, []
        elif line.startswith("# verdict:"):
            verdict = line[len("# verdict:"):].strip()
        elif name and line[:1] in ("-", "+") and not line.startswith(("--- ", "+++ ")):
            lines.append(_norm(line))
    if name:
        out.append((name, verdict, tuple(lines)))
    return out


def _function(name: str) -> str:
    """The mutated function, module included (the mutant number dropped)."""
    return re.sub(r"__mutmut_\d+$", "", name)


def _table(text: str):
    """(name, verdict, changed lines or None) per table row."""
    for line in text.splitlines():
        row = line.strip()
        m = re.match(r"^\|\s*(\S+__mutmut_\d+)\s*\|(.*)\|\s*$", row)
        if not m:
            continue
        name, rest = m.group(1), m.group(2).strip()
        change = None
        if rest.startswith("`"):  # | name | `- old` / `+ new` | verdict | (cells may hold |)
            cut = rest.rfind("` |")
            change = tuple(_norm(c.replace("\\|", "|"))  # Markdown's escaped pipe
                           for c in re.findall(r"`([-+][^`]*)`", rest[:cut + 1]))
            rest = rest[cut + 3:].strip()
        yield name, rest, change or None


def main(argv: list[str]) -> int:
    new_file, *judged = argv
    by_lines, by_name = {}, {}
    for path in judged:
        text = open(path, encoding="utf-8").read()
        if "## " in text and "# verdict:" in text:
            for name, verdict, lines in _blocks(text):
                if verdict and verdict != "NOT JUDGED":
                    by_lines[(_function(name), lines)] = verdict
        else:
            for name, verdict, change in _table(text):
                if change:
                    by_lines[(_function(name), change)] = verdict
                by_name[name] = (verdict, change)
    tally = Counter()
    for name, _, lines in _blocks(open(new_file, encoding="utf-8").read()):
        verdict = by_lines.get((_function(name), lines))
        if verdict is None:
            hit = by_name.get(name)  # the full name; mutant numbers shift with the source
            # by name only where the row names no change (trusted only while the function
            # is unchanged), or its change is part of this mutant's (a multi-line change
            # written on one line)
            if hit and (hit[1] is None or all(a in lines for a in hit[1])):
                verdict = hit[0]
        kind = ("not judged" if not verdict else "equivalent"
                if verdict.lower().startswith(("equivalent", "not meaningful")) else
                "judged, not equivalent")
        tally[kind] += 1
        print(f"## {name}\n# verdict: {verdict or 'NOT JUDGED'}")
        print("\n".join(lines))
    print(dict(tally), file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
