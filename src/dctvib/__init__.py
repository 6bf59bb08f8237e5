"""dctvib: torsional vibration of dual clutch transmission powertrains.

Implements and extends P. D. Walker and N. Zhang, "Transmission of Engine
Harmonics to Synchronizer Mechanisms in Dual Clutch Transmissions",
ASME J. Vib. Acoust. 136(5), 051015 (2014). SI units throughout.
"""

from .analysis import ModalResult, modal_analysis, undamped_modes
from .errors import DctvibError
from .model import TorsionalNetwork, assemble
from .presets import Powertrain, powertrain

__version__ = "0.1.0"
__all__ = ["ModalResult", "modal_analysis", "undamped_modes", "DctvibError",
           "TorsionalNetwork", "assemble", "Powertrain", "powertrain", "__version__"]
