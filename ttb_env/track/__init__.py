"""Track: irregularity spectra and samples."""
from .irregularity import TrackIrregularity, generate
from .spectra import COMPONENTS, SPECTRUM_NAMES, Spectrum, by_name, chinese_ballastless, fra, german

__all__ = ["COMPONENTS", "SPECTRUM_NAMES", "Spectrum", "TrackIrregularity", "by_name",
           "chinese_ballastless", "fra", "generate", "german"]
