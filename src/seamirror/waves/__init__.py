"""Waves from wind: spectrum, FFT tiles (geometry cascades + bump tile), the WaveModel."""

from .model import BumpTile, WaveModel
from .ocean import OceanWaves
from .spectrum import WindSea

__all__ = ["BumpTile", "OceanWaves", "WaveModel", "WindSea"]
