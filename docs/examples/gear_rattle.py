"""Gear rattle of the input mesh with backlash.

The single lay-shaft powertrain in 4th gear with the input mesh i1 flexible (ISO 6336
default stiffness) and a total clearance of 1 mrad, vehicle free with the road load
balancing the mean torque, inline-4 at 100 rad/s and a light 20 N m, simulated with every
contact change located. The table gives the rattle metrics after 0.3 s; the figure shows
the relative mesh displacement against the clearance.

Writes: rattle.png, rattle_metrics.csv
"""

import matplotlib.pyplot as plt

from dctvib import powertrain
from dctvib.timedomain.rattle import rattle
from dctvib.timedomain.transient import operating_point, powertrain_loads

speed, torque = 100.0, 20.0
pt = powertrain("single", gear=4, meshes={"i1": {"backlash": 0.001}})
op = operating_point(pt, speed=speed, torque=torque, balance="incline")
loads = powertrain_loads(pt, "inline4", speed=speed, torque=torque, incline=op.incline)
res = rattle(pt.system, loads, 0.6, initial="periodic", sample_interval=2e-4)
metrics = res.metrics(t_from=0.3)
metrics.to_csv("rattle_metrics.csv", index=False)
print(metrics.T.to_string(header=False))

res.plot()
plt.gcf().savefig("rattle.png", dpi=110, bbox_inches="tight")
