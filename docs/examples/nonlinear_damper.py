"""Nonlinear damper: harmonic balance over engine speed.

The paper's alternative 3 damper (asymmetric hysteresis, Eq. 21) in the grounded single
lay-shaft powertrain, 4th gear, inline-4 at 100 N m: the periodic response of the
synchronizer followed from 50 to 300 rad/s by pseudo-arc-length continuation of the
harmonic balance, with Floquet stability, against the linear damper's curve (Fig. 13).

Writes: nonlinear_damper.png, nonlinear_damper.csv
"""

import matplotlib.pyplot as plt

from dctvib import powertrain
from dctvib.nonlinear.harmonic_balance import continue_speed
from dctvib.presets.dampers import damper, damper_system

pt = powertrain("single", gear=4, vehicle="grounded")
alt3 = damper("alt3", K1=float(pt.parameters.values["K1"]))
system = damper_system(pt, alt3)
curve = continue_speed(system, "inline4", 50.0, 300.0, torque=100.0, n_points=60)
df = curve.to_dataframe("synchronizer")
df.to_csv("nonlinear_damper.csv", index=False)
print(f"harmonics H = {curve.harmonics}, largest residual {curve.max_residual:.1e}, "
      f"{len(df)} points, folds: {bool(curve.turning_points)}")
print(df.iloc[:: max(1, len(df) // 10)].to_string(index=False))

curve.plot("synchronizer", "angle")
plt.gcf().savefig("nonlinear_damper.png", dpi=110, bbox_inches="tight")
