"""Synchronizer engagement with and without the engine harmonics.

One engagement of the shipped default `walker2014-dct-synchronizer` on the single lay-shaft
powertrain in 4th gear (selecting 5th), inline-4 at 100 rad/s and 100 N m, vehicle free
with the road load balancing the mean torque. The same engagement is rerun on the mean
engine torque alone; the table lists both and their difference (the paper's question).

Writes: engagement.png, engagement_summary.csv
"""

import matplotlib.pyplot as plt
import pandas as pd

from dctvib.timedomain.engagement import engagement

r = engagement("single", gear=4, engine="inline4", speed=100.0, torque=100.0)
keys = ["sync_time_s", "sync_friction_work_j", "peak_specific_friction_power_w_mm2",
        "min_lock_ratio", "dog_contact_slip_rad_s", "second_bump_force_n", "complete_time_s"]
rows = [{"quantity": k,
         "with_harmonics": float(r.summary[k]),
         "mean_torque_only": float(r.summary["without_harmonics"][k]),
         "difference": float(r.summary["harmonics_effect"][k])} for k in keys]
table = pd.DataFrame(rows)
table.to_csv("engagement_summary.csv", index=False)
print(table.to_string(index=False))

r.plot()
plt.gcf().savefig("engagement.png", dpi=110, bbox_inches="tight")
