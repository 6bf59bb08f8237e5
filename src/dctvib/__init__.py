"""dctvib: torsional vibration of dual clutch transmission powertrains.

Implements and extends P. D. Walker and N. Zhang, "Transmission of Engine
Harmonics to Synchronizer Mechanisms in Dual Clutch Transmissions",
ASME J. Vib. Acoust. 136(5), 051015 (2014). SI units throughout.
"""

from .errors import DctvibError

__version__ = "0.1.0"
__all__ = ["ModalResult", "modal_analysis", "undamped_modes", "DctvibError",
           "TorsionalNetwork", "assemble", "Powertrain", "powertrain", "load_driveline", "rpm",
           "__version__"]

# imported on first use (PEP 562), so that ``import dctvib`` (and the command line's
# start-up, which an early Ctrl-C may interrupt) does not load the numerical stack
_LAZY = {"ModalResult": ".linear", "modal_analysis": ".linear",
         "undamped_modes": ".linear", "TorsionalNetwork": ".model", "assemble": ".model",
         "Powertrain": ".presets", "powertrain": ".presets", "load_driveline": ".driveline",
         "rpm": ".units"}


def __getattr__(name: str):
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name], __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'dctvib' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
