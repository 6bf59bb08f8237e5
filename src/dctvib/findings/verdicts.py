"""The paper's qualitative findings on Figs. 7, 9, 10 and 11, evaluated on a whole batch of
parameter sets at once (an ensemble), with the same tests the report applies to one set.

A *set* here is a pair: member k of the single lay-shaft ensemble with member k of the dual
one. The shipped ensembles are sampled jointly (:func:`.ensemble.generate_joint_ensemble`):
the pair has the same shared symbols (J1, J2, K1, C1, K2, K5, C5; J6 fixed), so a
comparative finding (dual against single) compares the transmissions with the same engine,
damper, input shaft and vehicle; for ensembles sampled one model at a time the pairing is
by index only and the shared parameters differ. Each
study is one batched steady-state call per model on the grounded model (Eqs. 16-19) at the
paper's operating point; the batch is (sets, variants).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..linear.steady_state import steady_state
from ..parameters import GEARS, load_parameter_set, operating_point

__all__ = ["FindingVerdict", "EnsembleVerdicts", "evaluate_findings", "FINDINGS",
           "robustness_label"]

MODELS = ("single", "dual")
SYNC = "synchronizer"
QUANTITIES = ("angle_p2p_rad", "velocity_p2p_rad_s", "acceleration_p2p_rad_s2")
ENGINES = ("inline4", "inline6", "v8")

#: key -> (statement, metric description); order as in the report's forced-response section.
FINDINGS = {
    "fig7_inline4_largest": (
        "Fig. 7: the four-cylinder engine gives the largest response of element 4 in both "
        "transmissions.",
        "smallest inline4 / largest other engine peak-to-peak over models and quantities"),
    "fig7c_v8_half": (
        "Fig. 7(c): with the V8 the dual lay-shaft's peak-to-peak is about half of the "
        "single's (dual / single in [0.35, 0.65] for angle, velocity and acceleration).",
        "V8 dual / single angle peak-to-peak"),
    "fig9_gear_trend": (
        "Fig. 9: the response amplitude of element 4 rises as the gear ratio falls (first "
        "to sixth gear).",
        "smallest ratio of consecutive gears' angle peak-to-peak (> 1: rising)"),
    "fig10_soft_isolates": (
        "Fig. 10: a soft damper spring (K1 = 500, 1000 N m/rad) isolates the transmission "
        "better than the stiffer dampers (10 000, 50 000 N m/rad).",
        "largest soft / stiff angle peak-to-peak ratio (< 1: isolates)"),
    "fig10d_stiff_worst": (
        "Fig. 10(d): the near-rigid damper (K1 = 50 000 N m/rad) transmits the largest "
        "vibration to element 4.",
        "K1 (N m/rad) with the largest single lay-shaft angle peak-to-peak"),
    "fig11_c1_increases": (
        "Fig. 11: increasing C1 does not reduce the peak-to-peak of element 4; it "
        "increases it.",
        "smallest ratio of consecutive C1 values' angle peak-to-peak (>= 1: non-decreasing)"),
    "dual_below_single": (
        "Figs. 7-11: the dual lay-shaft transmits less vibration to the synchronizer than the "
        "single lay-shaft.",
        "largest dual / single angle peak-to-peak over all variants of the four studies"),
}


def robustness_label(k: int, n: int) -> str:
    """``robust (holds in all)``, ``robust (fails in all)`` or ``parameter-dependent``."""
    if k == n:
        return "robust: holds in all"
    if k == 0:
        return "robust: fails in all"
    return "parameter-dependent"


@dataclass(frozen=True)
class FindingVerdict:
    """One finding over the sets: per-set verdict and metric."""

    key: str
    statement: str
    metric_name: str
    holds: np.ndarray  # (N,) bool
    metric: np.ndarray  # (N,) float

    @property
    def count(self) -> int:
        """Sets in which the finding holds."""
        return int(self.holds.sum())

    @property
    def label(self) -> str:
        """Robustness label."""
        return robustness_label(self.count, self.holds.size)

    def distribution(self) -> str:
        """The metric's spread: quantiles, or counts for a categorical metric."""
        m = self.metric
        u = np.unique(m)
        if u.size <= 6:
            return ", ".join(f"{v:g}: {int(np.sum(m == v))}" for v in u)
        q = np.quantile(m, [0.0, 0.05, 0.5, 0.95, 1.0])
        return ("min {:.3g}, 5 % {:.3g}, median {:.3g}, 95 % {:.3g}, max {:.3g}"
                .format(*q))


@dataclass(frozen=True)
class EnsembleVerdicts:
    """Every finding evaluated on N sets."""

    findings: tuple[FindingVerdict, ...]
    n_sets: int

    def __getitem__(self, key: str) -> FindingVerdict:
        for f in self.findings:
            if f.key == key:
                return f
        raise KeyError(key)

    def to_dataframe(self):
        """One row per finding: holds_in, n_sets, label, distribution of the metric."""
        import pandas as pd

        return pd.DataFrame([{"finding": f.key, "holds_in_sets": f.count,
                              "n_sets": f.holds.size, "robustness": f.label,
                              "metric": f.metric_name, "metric_distribution": f.distribution()}
                             for f in self.findings])

    def per_set_dataframe(self):
        """One row per set: each finding's verdict and metric."""
        import pandas as pd

        data = {"set": np.arange(self.n_sets)}
        for f in self.findings:
            data[f"{f.key}_holds"] = f.holds
            data[f"{f.key}_metric"] = f.metric
        return pd.DataFrame(data)


def _p2p(model, base, members, over, engines, op):
    from ..presets import powertrain

    o = {k: np.asarray(v, float)[:, None] for k, v in members.items()}
    o.update({k: np.asarray(v, float)[None, :] for k, v in over.items()})
    pt = powertrain(model, base, op["gear"], vehicle="grounded", overrides=o)
    res = steady_state(pt.system, engines or op["engine"], op["engine_speed_rad_s"],
                       op["mean_torque_nm"])
    n = len(next(iter(members.values())))
    return {q: np.broadcast_to(res.peak_to_peak(q.split("_")[0], SYNC),
                               (n, res.batch_shape[-1])) for q in QUANTITIES}


def study_p2p(members: Mapping[str, Mapping[str, np.ndarray]], params: str =
              "walker2014-table1-fit") -> dict:
    """Peak-to-peak of element 4, ``{study: {model: {quantity: (N, variants)}}}``.

    ``members[model]`` maps parameter names to arrays (N,) (the sets); parameters not
    given keep the values of ``params``.
    """
    from ..errors import ParameterError

    op = operating_point()
    ps = load_parameter_set(params)
    missing = [f"gear{g}" for g in GEARS if f"gear{g}" not in ps.gear_ratios]
    if missing:
        raise ParameterError(f"missing gear ratio in set {ps.name!r} (Fig. 9 needs gears "
                             f"{GEARS[0]}-{GEARS[-1]})", field=missing[0], value=None)
    ratios = np.array([ps.gear_ratios[f"gear{g}"].value for g in GEARS])
    K1 = np.array(op["K1_values_n_m_per_rad"], float)
    C1 = np.array(op["C1_values_n_m_s_per_rad"], float)
    studies = {"fig7": ({}, list(ENGINES)), "fig9": ({"i1": ratios}, None),
               "fig10": ({"K1": K1}, None), "fig11": ({"C1": C1}, None)}
    out = {}
    for key, (over, engines) in studies.items():
        out[key] = {}
        for m in MODELS:
            mem = {k: v for k, v in members[m].items() if k not in over}
            if not mem:
                mem = {"J1": np.array([ps.tables[m]["J1"].value])}
            out[key][m] = _p2p(m, ps, mem, over, engines, op)
    return out


def evaluate_findings(members: Mapping[str, Mapping[str, np.ndarray]],
                      params: str = "walker2014-table1-fit") -> EnsembleVerdicts:
    """Evaluate :data:`FINDINGS` on every set (batched), exactly as the report does for
    one set (:mod:`dctvib.reporting.sections.forced_response`)."""
    st = study_p2p(members, params)
    A = QUANTITIES[0]
    f7, f9, f10, f11 = st["fig7"], st["fig9"], st["fig10"], st["fig11"]
    res = {}
    # Fig. 7: inline four largest in every model and quantity (argmax == 0)
    h = np.ones(len(f7["single"][A]), bool)
    met = np.full(h.shape, np.inf)
    for m in MODELS:
        for q in QUANTITIES:
            p = f7[m][q]
            h &= np.argmax(p, axis=1) == 0
            met = np.minimum(met, p[:, 0] / p[:, 1:].max(axis=1))
    res["fig7_inline4_largest"] = (h, met)
    v8 = np.stack([f7["dual"][q][:, 2] / f7["single"][q][:, 2] for q in QUANTITIES])
    res["fig7c_v8_half"] = (np.all((v8 >= 0.35) & (v8 <= 0.65), axis=0), v8[0])
    # Fig. 9: strictly increasing over gears 1-6
    h = np.all([np.all(np.diff(f9[m][A], axis=1) > 0, axis=1) for m in MODELS], axis=0)
    met = np.min([np.min(f9[m][A][:, 1:] / f9[m][A][:, :-1], axis=1) for m in MODELS], axis=0)
    res["fig9_gear_trend"] = (h, met)
    # Fig. 10: soft (first two) below stiff (last two)
    h = np.all([np.all(f10[m][A][:, :2, None] < f10[m][A][:, None, 2:], axis=(1, 2))
                for m in MODELS], axis=0)
    met = np.max([f10[m][A][:, :2].max(axis=1) / f10[m][A][:, 2:].min(axis=1)
                  for m in MODELS], axis=0)
    res["fig10_soft_isolates"] = (h, met)
    K1 = np.array(operating_point()["K1_values_n_m_per_rad"], float)
    h = np.all([np.argmax(f10[m][q], axis=1) == 3 for m in MODELS for q in QUANTITIES],
               axis=0)
    res["fig10d_stiff_worst"] = (h, K1[np.argmax(f10["single"][A], axis=1)])
    # Fig. 11: non-decreasing in C1
    h = np.all([np.all(np.diff(f11[m][A], axis=1) >= 0, axis=1) for m in MODELS], axis=0)
    met = np.min([np.min(f11[m][A][:, 1:] / f11[m][A][:, :-1], axis=1) for m in MODELS],
                 axis=0)
    res["fig11_c1_increases"] = (h, met)
    # dual below single in every variant of every study
    r = np.concatenate([st[k]["dual"][A] / st[k]["single"][A] for k in st], axis=1)
    res["dual_below_single"] = (np.all(r < 1, axis=1), r.max(axis=1))
    out = tuple(FindingVerdict(k, FINDINGS[k][0], FINDINGS[k][1], np.asarray(res[k][0], bool),
                               np.asarray(res[k][1], float)) for k in FINDINGS)
    return EnsembleVerdicts(out, len(out[0].holds))
