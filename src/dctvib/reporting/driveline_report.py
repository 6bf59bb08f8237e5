"""The report of any driveline (``dctvib report --driveline FILE``): the same kind of
report as ``dctvib reproduce`` (modes, Campbell, forced response at every synchronizer,
engagement, rattle, verdicts with their robustness where they apply), built from a
:class:`~dctvib.driveline.Powertrain` and written as one self-contained HTML page or as a
folder (``index.html`` plus the CSV and PNG behind every table and figure).

``dctvib reproduce`` stays the paper's report (:func:`~dctvib.reporting.build_report`).
"""

from __future__ import annotations

import base64
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError
from .document import Section

__all__ = ["DrivelineContext", "DrivelineReport", "build_driveline_report",
           "DEFAULT_SPEED_RANGE_RAD_S", "DEFAULT_SAMPLES", "DEFAULT_MEMBERS",
           "DEFAULT_MEMBER_SAMPLES"]

#: Engine speed range of the Campbell chart and the forced response, rad/s (about 480 to
#: 5700 rpm: idle to the rated speed of a passenger-car engine, the paper's Fig. 6 range
#: ends at 600 rad/s).
DEFAULT_SPEED_RANGE_RAD_S = (50.0, 600.0)
N_SPEEDS = 300
#: Monte Carlo engagements per synchronizer (over crank angle and dog offset): the 95 %
#: Wilson half-width of a probability is at most 0.069 with 200 samples.
DEFAULT_SAMPLES = 200
#: Members of the robustness ensemble (a scrambled Sobol' sequence over the ranges of the
#: synchronizer set's assumed values) and engagements per member (the same random inputs
#: in every member: common random numbers).
DEFAULT_MEMBERS = 8
DEFAULT_MEMBER_SAMPLES = 32


@dataclass
class DrivelineContext:
    """What the driveline report's sections get.

    Attributes
    ----------
    powertrain : Powertrain
        The driveline's powertrain (gear, vehicle free or grounded, overrides).
    engine : str
        Engine (Table 2 preset name or TOML file).
    speed : float
        Engine speed of the operating point, rad/s.
    torque : float
        Mean engine torque, N m.
    speeds : ndarray
        Engine speeds of the Campbell chart and the forced response, rad/s.
    samples, seed : int
        Monte Carlo engagements per synchronizer and their seed.
    members, member_samples : int
        Robustness ensemble: members and engagements per member (0 members: none).
    cache : dict
        Results shared between sections.
    """

    powertrain: object
    engine: str
    speed: float
    torque: float
    speeds: np.ndarray
    samples: int = DEFAULT_SAMPLES
    seed: int = 0
    members: int = DEFAULT_MEMBERS
    member_samples: int = DEFAULT_MEMBER_SAMPLES
    cache: dict = field(default_factory=dict)

    @property
    def label(self) -> str:
        """The driveline's short name for titles (never "lay-shaft" for a user's)."""
        return self.powertrain.label

    @property
    def operating_point(self) -> str:
        """The operating point as text (engine, torque, speed, gear, vehicle)."""
        pt = self.powertrain
        vehicle = ("grounded" if pt.grounded else "free") if \
            pt.driveline.roles.vehicle else "none"
        return (f"{self.engine} engine, {self.torque:g} N m at {self.speed:g} rad/s "
                f"({self.speed * 30 / np.pi:.0f} rpm), gear {pt.parameters.gear}, "
                f"vehicle {vehicle}")


@dataclass
class DrivelineReport:
    """A built driveline report: its sections and how long they took.

    Attributes
    ----------
    context : DrivelineContext
    sections : list of Section
    timings_s : dict
        Section key -> seconds it took to build (numerics and figures).
    """

    context: DrivelineContext
    sections: list[Section]
    timings_s: dict[str, float]

    @property
    def elapsed_s(self) -> float:
        """Seconds the sections took in all."""
        return float(sum(self.timings_s.values()))

    @property
    def findings(self) -> list:
        """Every finding once, in page order (as the glance lists them)."""
        from .glance import unique_findings

        return [f for _, _, f in unique_findings(self.sections)]

    def html(self, assets: dict[str, str] | None = None) -> str:
        """The page; ``assets`` maps ``NAME.csv`` / ``NAME.png`` to what it links (default:
        every table and figure embedded as a ``data:`` URI, a page on its own)."""
        from .builder import _render

        if assets is None:
            assets = self._encoded()
        ctx = self.context
        pt = ctx.powertrain
        return _render(self.sections, pt.parameters.set_name, "driveline_report.html",
                       assets, label=ctx.label, title=pt.driveline.title or ctx.label,
                       operating_point=ctx.operating_point,
                       elapsed=f"{self.elapsed_s:.1f}")

    def _encoded(self) -> dict[str, str]:
        out = {}
        for sec in self.sections:
            for t in sec.tables:
                data = t.frame.to_csv(index=False).encode()
                out[f"{t.name}.csv"] = "data:text/csv;base64," + base64.b64encode(data).decode()
            for f in sec.figures:
                out[f"{f.name}.png"] = "data:image/png;base64," + base64.b64encode(
                    _png(f)).decode()
        return out

    def write(self, path: str | Path, force: bool = False) -> Path:
        """Write the report: ``path`` ending in ``.html``: one self-contained page (figures
        and CSV embedded), written atomically; else a folder (``index.html``, ``NAME.csv``,
        ``NAME.png``) replaced as a whole once complete (as ``dctvib reproduce``'s; a
        non-empty folder that is not a dctvib report only with ``force``).

        Raises
        ------
        InputError
            ``--out``: a missing parent folder, a folder that could lose a user's files.
        """
        path = Path(path)
        check_out(path, force)
        if path.suffix.lower() in (".html", ".htm"):
            from ..files import atomic_write

            page = self.html().encode()
            atomic_write(path, lambda tmp: Path(tmp).write_bytes(page), field="--out")
            return path
        self._write_folder(path)
        return path / "index.html"

    def _write_folder(self, out: Path) -> None:
        from .builder import write_folder

        def fill(tmp: Path) -> None:
            for sec in self.sections:
                for t in sec.tables:
                    t.frame.to_csv(tmp / f"{t.name}.csv", index=False)
                for f in sec.figures:
                    (tmp / f"{f.name}.png").write_bytes(_png(f))
            (tmp / "index.html").write_text(self.html(assets={}), encoding="utf-8")

        write_folder(out, fill)


def _png(fig) -> bytes:
    """The PNG of a report figure (:func:`_draw`)."""
    return fig.png


def _draw(sec: Section) -> None:
    """Draw each of ``sec``'s figures once (:func:`.figures.write_figure`, the report's
    checks and repairs), keep its PNG (``Figure.png``) and close it."""
    import tempfile

    import matplotlib.pyplot as plt

    from .figures import write_figure

    with tempfile.TemporaryDirectory() as d:
        for f in sec.figures:
            p = Path(d) / f"{f.name}.png"
            write_figure(f.figure, p)
            plt.close(f.figure)
            f.figure, f.png = None, p.read_bytes()


def check_out(path: Path, force: bool = False) -> None:
    """Refuse an ``--out`` the report cannot be written to, before any work: a missing
    parent folder, an existing folder named ``*.html``, and for a folder what
    :func:`~dctvib.reporting.builder.check_output_folder` refuses.

    Raises
    ------
    InputError
        Naming ``--out``.
    """
    from .builder import check_output_folder

    text = str(path)
    parent = path.parent if str(path.parent) else Path(".")
    if not text.strip():
        raise InputError("an empty name", field="--out", value=text)
    if not parent.is_dir():
        raise InputError("parent directory does not exist", field="--out", value=text)
    if path.suffix.lower() in (".html", ".htm"):
        if path.is_dir():
            raise InputError("is a directory: give a file name ending in .html or a folder",
                             field="--out", value=text)
        if not os.access(parent, os.W_OK | os.X_OK):
            raise InputError("parent directory is not writable", field="--out", value=text)
        return
    check_output_folder(path, force)


def build_driveline_report(powertrain, engine: str | None = None, speed=100.0,
                           torque: float = 100.0, *,
                           speed_range: tuple[float, float] = DEFAULT_SPEED_RANGE_RAD_S,
                           samples: int = DEFAULT_SAMPLES, seed: int = 0,
                           members: int = DEFAULT_MEMBERS,
                           member_samples: int = DEFAULT_MEMBER_SAMPLES,
                           sections: Sequence[Callable] | None = None,
                           progress: Callable[[str], None] | None = None) -> DrivelineReport:
    """Build the report of one driveline's powertrain (write it with
    :meth:`DrivelineReport.write`).

    Parameters
    ----------
    powertrain : Powertrain, Driveline or str
        ``Driveline.powertrain(...)`` (any gear, vehicle, overrides), a loaded
        :class:`~dctvib.driveline.Driveline` or a driveline file / shipped name (its
        default gear, vehicle free).
    engine : str, optional
        Engine preset or TOML file (default: the driveline file's ``[engine]``).
    speed : float or str
        Engine speed of the operating point, rad/s (> 0), or with a unit (``"1500rpm"``).
    torque : float
        Mean engine torque, N m.
    speed_range : (float, float) or array_like
        Engine speeds of the Campbell chart and the forced response, rad/s: (LOW, HIGH)
        (:data:`N_SPEEDS` evenly spaced) or the increasing speeds themselves; extended to
        include ``speed`` when it lies outside.
    samples, seed : int
        Monte Carlo engagements per synchronizer, seed.
    members, member_samples : int
        Robustness ensemble over the synchronizer set's ranges (0 members: none).
    sections : sequence of callables, optional
        Section builders (default :data:`dctvib.reporting.driveline_sections.SECTIONS`).
    progress : callable, optional
        Called with each section's title as it starts.

    Raises
    ------
    InputError
        Bad input, naming it (nothing is built).
    """
    from .. import validate as va
    from ..driveline import Driveline, load_driveline
    from ..excitation import check_speed, check_torque
    from ..excitation import engine as engine_preset
    from .driveline_sections import SECTIONS
    from .figures import report_style

    if isinstance(powertrain, str | Path | Driveline):
        powertrain = load_driveline(powertrain).powertrain()
    if not hasattr(powertrain, "driveline") or not hasattr(powertrain, "system"):
        raise InputError("give a driveline's Powertrain, a Driveline or a driveline file",
                         field="powertrain", value=type(powertrain).__name__)
    if powertrain.parameters.batch_shape:
        raise InputError("the report is of one powertrain, not a batch of variants",
                         field="powertrain", value=powertrain.parameters.batch_shape)
    engine = powertrain.driveline.engine if engine is None else engine
    speed = check_speed(speed, "speed")
    if speed <= 0:  # as dctvib engage: no engine orders, no engagement at rest
        raise InputError("must be > 0 rad/s", field="speed", value=speed)
    torque = check_torque(torque, "torque")
    # a bad name or file, or an engine that refuses this operating point, fails here
    engine_preset(engine, speed=speed, torque=torque)
    try:
        grid = np.array([check_speed(v, "speed_range") for v in np.ravel(speed_range)])
    except TypeError:
        raise InputError("give (LOW, HIGH) or increasing speeds, rad/s", field="speed_range",
                         value=speed_range) from None
    if grid.size < 2 or grid[0] <= 0 or np.any(np.diff(grid) <= 0):
        raise InputError("give (LOW, HIGH) or increasing speeds, rad/s, above 0",
                         field="speed_range", value=speed_range)
    if grid.size == 2:  # (LOW, HIGH), extended to the operating speed
        grid = np.linspace(min(grid[0], speed), max(grid[1], speed), N_SPEEDS)
    elif not grid[0] <= speed <= grid[-1]:
        grid = np.union1d(grid, [speed])  # the operating speed joins the given speeds
    ctx = DrivelineContext(
        powertrain, str(engine), speed, torque, grid,
        va.integer(samples, "samples", low=2, high=100_000), va.seed(seed),
        va.integer(members, "members", low=0, high=4096),
        va.integer(member_samples, "member_samples", low=2, high=100_000))
    import matplotlib

    matplotlib.use("Agg")
    done, timings = [], {}
    for build in (SECTIONS if sections is None else sections):
        if progress:
            progress(getattr(build, "title", build.__module__.rsplit(".", 1)[-1]))
        t0 = time.perf_counter()
        with report_style():
            sec = build(ctx)
            _draw(sec)
        timings[sec.key] = time.perf_counter() - t0
        done.append(sec)
    return DrivelineReport(ctx, done, timings)
