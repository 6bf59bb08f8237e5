"""Layer 1b: the driveline description (above :mod:`dctvib.model`, below presets and
analyses): driveline files (TOML) with named parameters, elements, a gear table and
roles, loaded into a :class:`Driveline` that builds its :class:`Powertrain`."""

from .driveline import Driveline, DrivelineParameters, Parameter
from .export import export_driveline
from .load import driveline_path, load_driveline, shipped_drivelines
from .powertrain import PAPER_MODELS, Powertrain, Transmission

__all__ = ["Driveline", "DrivelineParameters", "Parameter", "export_driveline",
           "driveline_path", "load_driveline", "shipped_drivelines", "PAPER_MODELS",
           "Powertrain", "Transmission"]
