"""Natural frequencies of both transmissions.

Damped natural frequencies (Hz) and damping ratios of the single and dual lay-shaft
powertrains in 4th gear, full model with the vehicle free (the paper's Table 1), next to
the values the paper prints, and the mode shapes of the single lay-shaft model.

Writes: modal_both_models.csv, mode_shapes_single.png
"""

import matplotlib.pyplot as plt
import pandas as pd

from dctvib import modal_analysis, powertrain
from dctvib.parameters import paper_table

rows = []
for model in ("single", "dual"):
    modes = modal_analysis(powertrain(model, gear=4).system)
    df = modes.to_dataframe()
    df.insert(0, "model", model)
    paper = paper_table("table1", model)          # Table 1: mode 1 is the rigid mode
    df["paper_frequency_hz"] = paper.frequency_hz
    df["paper_damping_ratio"] = paper.damping_ratio
    rows.append(df)
table = pd.concat(rows, ignore_index=True)
table = table[["model", "mode", "kind", "frequency_hz", "paper_frequency_hz",
               "damping_ratio", "paper_damping_ratio"]]
table.to_csv("modal_both_models.csv", index=False)
print(table.to_string(index=False))

fig, ax = plt.subplots(figsize=(7, 4))
modal_analysis(powertrain("single", gear=4).system).plot(ax=ax)
fig.tight_layout()
fig.savefig("mode_shapes_single.png", dpi=110, bbox_inches="tight")
