"""Layer 2: parameter sets (TOML data with provenance) and their resolution per model."""

from .paper_results import (
    PAPER_DAMPING_PRECISION,
    PAPER_FREQUENCY_PRECISION_HZ,
    PaperTable,
    operating_point,
    paper_table,
)
from .parameter_set import (
    DEFAULT_SET,
    MODELS,
    Parameters,
    ParameterSet,
    check_gear,
    check_model,
    check_value,
    load_parameter_set,
    shipped_sets,
)
from .schema import Provenance
from .symbols import GEARS, MODEL_SYMBOLS, SYMBOLS, VEHICLE_SYMBOLS

__all__ = ["DEFAULT_SET", "MODELS", "Parameters", "ParameterSet", "check_gear", "check_model",
           "check_value", "load_parameter_set", "shipped_sets", "Provenance", "GEARS",
           "MODEL_SYMBOLS", "SYMBOLS", "VEHICLE_SYMBOLS", "PAPER_DAMPING_PRECISION",
           "PAPER_FREQUENCY_PRECISION_HZ", "PaperTable", "operating_point", "paper_table"]
