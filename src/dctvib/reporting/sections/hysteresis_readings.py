"""Report section: the nonlinear findings (Figs. 12-13) under each reading of Eq. 21.

Eq. 21 is garbled in the source. Besides dctvib's default reading (hysteresis level set by
the sign of the twist) two readings are run through the same harmonic balance
(:mod:`dctvib.calibration.hysteresis`): drive/coast friction depending on the
relative velocity only, and stage-dependent hysteresis. Only alt3 and alt4 (H1 != H2)
differ between readings; the default reading's results are reused from the nonlinear
section when it ran first.
"""

from __future__ import annotations

import pandas as pd

from ...calibration.hysteresis import READINGS, STAGE_ANGLE_RAD
from ...calibration.model_forms import (
    NONLINEAR_KINDS,
    hysteresis_readings,
    nonlinear_findings_by_reading,
)
from ..document import Finding, ReportContext, Section, Table
from .robustness import attach

VARYING = ("alt3", "alt4")


def _sign_rows(ctx) -> pd.DataFrame:
    cached = ctx.cache.get("nonlinear_results")
    if not cached:
        return hysteresis_readings(ctx.params, readings=("sign",))
    rows = []
    for (model, kind), (_, r) in cached.items():
        k = r.dof("synchronizer")
        rows.append({"reading": "sign", "model": model, "damper": kind.value,
                     "angle_p2p_rad": float(r.angle_p2p_rad[k]),
                     "velocity_p2p_rad_s": float(r.velocity_p2p_rad_s[k]),
                     "acceleration_p2p_rad_s2": float(r.acceleration_p2p_rad_s2[k]),
                     "residual": float(r.residual), "stable": bool(r.stable)})
    return pd.DataFrame(rows)


def readings_table(ctx: ReportContext) -> pd.DataFrame:
    """Element 4's peak-to-peak per reading, model and damper alternative."""
    sign = _sign_rows(ctx)
    sign = sign[sign.damper.isin(NONLINEAR_KINDS)]
    parts = [sign]
    for reading in READINGS[1:]:
        same = sign[~sign.damper.isin(VARYING)].assign(reading=reading)
        parts += [same, hysteresis_readings(ctx.params, readings=(reading,), kinds=VARYING)]
    return pd.concat(parts, ignore_index=True)


def build(ctx: ReportContext) -> Section:
    """Figs. 12-13's findings per hysteresis reading."""
    sec = Section("hysteresis-readings", "Eq. 21 readings: do the nonlinear findings "
                                         "depend on them?")
    sec.paragraphs.append(
        "Three readings of the garbled Eq. 21, with v the damper's twist rate, x = -twist "
        "and s = tanh(v / 1 rad/s). Sign (dctvib's default): T_H = s [H1/4 (1 + tanh(x / "
        "x_e)) + H2/4 (1 - tanh(x / x_e))], level H1/2 for x > 0 and H2/2 for x < 0. "
        "Drive-coast: T_H = s [H1 (1 + s) + H2 (1 - s)] / 4, +H1/2 winding up and -H2/2 "
        "unwinding, loop height (H1 + H2)/2, independent of x. Stage: T_H = s [H1/2 + "
        "(H2 - H1)/2 sigma(x)], level H1/2 inside the stage angles |x| < "
        f"{STAGE_ANGLE_RAD:g} rad (assumed) and H2/2 outside. Every reading dissipates "
        "(T_H v >= 0). With H1 = H2 (alt2) all three coincide; alt3 and alt4 (H1 = 10, "
        "H2 = 20 N m) are solved again by harmonic balance under the two new readings, in "
        "the same model form as the nonlinear section (mean engine torque applied for the "
        "staged alt4, not for alt3). The table is the shipped parameter set's; the findings "
        "below are also evaluated under all three readings on every ensemble set (harmonic "
        "balance per set, cached as shipped data).")
    table = readings_table(ctx)
    sec.tables.append(Table("hysteresis_readings_element4_p2p", "Element 4 peak-to-peak "
                            "per Eq. 21 reading and damper alternative", table))
    res = nonlinear_findings_by_reading(table)
    for key, ens_key, text in (
            ("strong", "readings_strong_variation", "The response of element 4 varies "
             "strongly across the nonlinear damper alternatives (largest / smallest >= 1.2)"),
            ("dual_below", "readings_dual_below", "The dual lay-shaft layout transmits less "
             "to element 4 for every damper alternative")):
        verdicts = {r: v[key] for r, v in res.items()}
        same = len(set(verdicts.values())) == 1
        sec.findings.append(attach(ctx, Finding(
            f"{text}, under every reading of Eq. 21.",
            "; ".join(f"{r}: {'holds' if v else 'fails'} (largest/smallest single "
                      f"{res[r]['ratio_single']:.2f}, dual {res[r]['ratio_dual']:.2f})"
                      for r, v in verdicts.items())
            + (". The conclusion does not depend on the reading (shipped set)." if same else
               ". The conclusion depends on the reading (shipped set)."),
            all(verdicts.values()) if same else None), ens_key))
    a = table[table.damper.isin(VARYING)].pivot_table(
        index=["model", "damper"], columns="reading", values="angle_p2p_rad")
    spread = ((a.max(axis=1) - a.min(axis=1)) / a.min(axis=1)).max()
    sec.findings.append(Finding(
        "How much the reading changes element 4's response (alt3, alt4) (dctvib "
        "observation, no verdict).",
        f"Largest relative difference of the angle peak-to-peak between readings: "
        f"{100 * spread:.1f} %.", None))
    return sec


build.title = "Eq. 21 readings: do the nonlinear findings depend on them?"
