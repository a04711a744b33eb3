"""The sea: wave spectra and their random-phase realisations, linear (Airy) wave kinematics."""

from tocabs.sea.kinematics import airy_kinematics, wavenumber
from tocabs.sea.spectra import WaveComponents, jonswap, pierson_moskowitz, realise

__all__ = ["WaveComponents", "airy_kinematics", "jonswap", "pierson_moskowitz", "realise", "wavenumber"]
