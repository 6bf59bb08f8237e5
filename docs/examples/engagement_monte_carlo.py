"""Monte Carlo of engagements over crank angle and dog offset.

500 engagements of the dual lay-shaft powertrain (4th gear, V8 at 100 rad/s, 100 N m),
each starting at a random crank angle and sleeve-to-dog offset (seeded): the histograms of
the synchronization time and the friction work, and the statistics (clash probability,
percentiles).

Writes: monte_carlo.png, monte_carlo_statistics.csv
"""

import matplotlib.pyplot as plt
import pandas as pd

from dctvib.timedomain.engagement import monte_carlo, prepare

setup = prepare("dual", 4, "v8", 100.0, 100.0)
mc = monte_carlo(setup, samples=500, seed=1)
rows = []
for name, value in mc.statistics.items():
    if isinstance(value, dict):
        rows += [{"statistic": f"{name}.{k}", "value": v} for k, v in value.items()
                 if isinstance(v, int | float)]
    elif isinstance(value, int | float):
        rows.append({"statistic": name, "value": value})
table = pd.DataFrame(rows)
table.to_csv("monte_carlo_statistics.csv", index=False)
print(table.to_string(index=False))

mc.plot()
plt.gcf().savefig("monte_carlo.png", dpi=110, bbox_inches="tight")
