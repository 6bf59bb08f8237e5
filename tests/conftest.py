"""Shared test helpers: in-process CLI runs (kept minimal on purpose)."""

from __future__ import annotations

from dataclasses import dataclass

import pytest


@dataclass(frozen=True)
class CliRun:
    """The outcome of one in-process ``dctvib`` call."""

    code: int
    out: str
    err: str

    @property
    def err_lines(self) -> list[str]:
        return [line for line in self.err.splitlines() if line.strip()]


@pytest.fixture
def run_cli(capsys):
    """Call ``dctvib.cli.main.main(argv)`` and return its exit code, stdout and stderr."""
    from dctvib.cli.main import main

    def run(*argv: str) -> CliRun:
        capsys.readouterr()  # drop anything printed before
        code = main([str(a) for a in argv])
        cap = capsys.readouterr()
        return CliRun(code, cap.out, cap.err)

    return run


# Mutation runs (tools/mutation.sh, `--hypothesis-profile=mutation`): a property test that
# fails under a mutant should fail fast, without shrinking its counterexample.
from hypothesis import Phase, settings  # noqa: E402

settings.register_profile("mutation", phases=[Phase.explicit, Phase.reuse, Phase.generate])
