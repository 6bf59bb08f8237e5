"""Driveline drawing of the single lay-shaft powertrain.

The paper's single lay-shaft DCT (Fig. 4 of Walker & Zhang 2014, vehicle free) as a
stick diagram: the input shaft with the engine, the torsional damper K1 (highlighted) and
the clutch on top, the lay shaft with the synchronizer hub below it (gear 3B meshing with
3A), the final drive and the vehicle at the bottom (5B meshing with 5A). Boxes widen with
log J; the table is where each inertia goes (column, row) and its J (kg m^2).

Writes: driveline_single.png
"""

import pandas as pd

from dctvib import powertrain
from dctvib.plotting.driveline import draw_driveline, driveline_layout

pt = powertrain("single", gear=4)
layout = driveline_layout(pt.network, first=pt.roles.engine)
table = pd.DataFrame([{"inertia": i.name, "element": i.label, "inertia_kg_m2": i.inertia,
                       "column": layout[i.name][0], "row": layout[i.name][1]}
                      for i in pt.network.inertias])
print(table.to_string(index=False))

fig = draw_driveline(pt.network, pt.roles, title="single lay-shaft DCT, 4th gear (Fig. 4)")
fig.savefig("driveline_single.png", dpi=110)
