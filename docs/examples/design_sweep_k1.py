"""Design sweep of the torsional damper and the gear ratio.

2000 designs of the single lay-shaft powertrain, Latin hypercube over the damper stiffness
K1 (500-50 000 N m/rad, log) and damping C1 (0-10 N m s/rad) and the engaged ratio i1
(0.69-3.9), each evaluated in batched calls: natural frequencies and the synchronizer's
peak-to-peak acceleration at 100 rad/s (inline-4, 100 N m). Rank-correlation sensitivities
and the best designs, and a scatter of the metric against each parameter.

Writes: sweep.png, sweep_best.csv
"""

import matplotlib.pyplot as plt

from dctvib.linear.design_sweep import DesignSpace, Dimension, Scale, design_sweep

space = DesignSpace((Dimension("K1", 500.0, 5e4, Scale.LOG),
                     Dimension("C1", 0.0, 10.0),
                     Dimension("i1", 0.69, 3.9)))
result = design_sweep("single", space, 2000, speed=100.0, torque=100.0, seed=0)
metric = "synchronizer_acceleration_p2p_rad_s2"
print(result.sensitivity(metric))
best = result.best(metric, n=5)
best.to_csv("sweep_best.csv", index=False)
print(best.to_string(index=False))

result.plot(metric)
plt.gcf().savefig("sweep.png", dpi=110, bbox_inches="tight")
