"""Layer 2: the paper's powertrains (single and dual lay-shaft DCT) as presets, built from
their shipped driveline files (``walker2014-single``, ``walker2014-dual``)."""

from .dual_layshaft import dual_layshaft_network
from .names import DOF_LABELS, ENGINE_INPUT, ROAD_LOAD_INPUT, Transmission
from .powertrain import PAPER_DRIVELINES, PAPER_ROLES, PRESETS, Powertrain, powertrain
from .single_layshaft import single_layshaft_network

__all__ = ["dual_layshaft_network", "single_layshaft_network", "DOF_LABELS", "ENGINE_INPUT",
           "ROAD_LOAD_INPUT", "Transmission", "PRESETS", "PAPER_ROLES", "PAPER_DRIVELINES",
           "Powertrain", "powertrain"]
