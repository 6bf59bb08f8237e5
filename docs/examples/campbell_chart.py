"""Campbell chart of the single lay-shaft powertrain.

Engine-order lines of the paper's inline-4 (Table 2) against the natural frequencies of
the grounded single lay-shaft model in 4th gear (Eqs. 16-18), the synchronizer's
order-resolved response over 50-600 rad/s, and the resonances crossed in that range.

Writes: campbell.png, campbell_crossings.csv
"""

import matplotlib.pyplot as plt
import numpy as np

from dctvib import powertrain
from dctvib.linear.campbell import campbell

pt = powertrain("single", gear=4, vehicle="grounded")
result = campbell(pt.system, "inline4", np.linspace(50.0, 600.0, 300), torque=100.0)
crossings = result.resonances()
crossings.to_csv("campbell_crossings.csv", index=False)
print(crossings.to_string(index=False))

fig = result.plot()  # the matplotlib Figure; legend and mode labels inside its canvas
fig.savefig("campbell.png", dpi=110)
plt.close(fig)
