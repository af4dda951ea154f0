"""Track: irregularity spectra and samples; the elastic rail support."""
from .irregularity import TrackIrregularity, generate
from .rail_support import RailSupport
from .spectra import COMPONENTS, SPECTRUM_NAMES, Spectrum, by_name, chinese_ballastless, fra, german

__all__ = ["COMPONENTS", "SPECTRUM_NAMES", "RailSupport", "Spectrum", "TrackIrregularity",
           "by_name", "chinese_ballastless", "fra", "generate", "german"]
