"""Remote-sensing reflectance of case-1 sea water from its inherent optical properties.

Case-1 water: everything in it but the water itself varies with the chlorophyll concentration
Chl (mg/m^3). Per wavelength (nm):

- absorption a = a_w + a_ph + a_cdm: pure water a_w (Pope & Fry 1997); phytoplankton
  a_ph = A(l) Chl^E(l) (Bricaud et al. 1998); coloured dissolved and detrital matter that
  covaries with it, a_cdm(l) = a_ph(440) exp(-S (l - 440)): in the open ocean it is about half
  the non-water absorption at 440 nm (Siegel et al. 2005), with the usual slope S = 0.018/nm;
- backscattering b_b = b_w / 2 + b_bp: sea water scatters b_w = 0.00288 (l / 500)^-4.32 1/m
  (Morel 1974), half of it backward; particles b_bp = [0.002 + 0.01 (0.5 - 0.25 log10 Chl)
  (l / 550)^v] 0.416 Chl^0.766, v = 0.5 (log10 Chl - 0.3) below 2 mg/m^3 and 0 above
  (Morel & Maritorena 2001, eq. 13-14);
- below the surface r_rs = g1 u + g2 u^2, u = b_b / (a + b_b), g1 = 0.089, g2 = 0.125; above it
  R_rs = 0.52 r_rs / (1 - 1.7 r_rs) (Lee, Carder & Arnone 2002, eq. 2-4), sr^-1.

The tables (``data/case1_optics.csv``, 10 nm from 400 to 700 nm) are the published ones;
``binned`` averages any of these over the sky's spectral bins (``sky.atmosphere_tables``).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from importlib import resources

import numpy as np

from ..sky import atmosphere_tables as bins


@dataclass(frozen=True)
class Case1:
    # sea water's scattering at 500 nm, 1/m, and its wavelength exponent (Morel 1974)
    b_w_500: float = 0.00288
    b_w_exponent: float = 4.32
    # CDM absorption at 440 nm as a fraction of the phytoplankton's, and its spectral slope /nm
    cdm_fraction: float = 1.0
    cdm_slope: float = 0.018
    # Lee et al. (2002): r_rs = g1 u + g2 u^2 below the surface ...
    g1: float = 0.089
    g2: float = 0.125
    # ... and R_rs = zeta r_rs / (1 - gamma r_rs) above it (zeta = t- t+ / n^2 at nadir)
    zeta: float = 0.52
    gamma: float = 1.7


CASE1 = Case1()


@functools.lru_cache(maxsize=1)
def tables() -> np.ndarray:
    """(31, 4) rows of wavelength nm, a_w, A_ph, E_ph as published (read once)."""
    text = resources.files("seamirror.water").joinpath("data/case1_optics.csv").read_text()
    data = np.loadtxt(text.splitlines(), delimiter=",", comments="#", skiprows=5)
    data.flags.writeable = False
    return data


def _column(name: str, wavelength_nm) -> np.ndarray:
    t = tables()
    col = {"a_w": 1, "A_ph": 2, "E_ph": 3}[name]
    return np.interp(np.asarray(wavelength_nm, np.float64), t[:, 0], t[:, col])


def absorption(chl: float, wavelength_nm) -> np.ndarray:
    """Total absorption a (1/m) of case-1 water at these wavelengths (ends held past 400/700)."""
    c = CASE1
    a_ph = _column("A_ph", wavelength_nm) * chl ** _column("E_ph", wavelength_nm)
    a_ph440 = _column("A_ph", 440.0) * chl ** _column("E_ph", 440.0)
    lam = np.asarray(wavelength_nm, np.float64)
    a_cdm = c.cdm_fraction * a_ph440 * np.exp(-c.cdm_slope * (lam - 440.0))
    return _column("a_w", lam) + a_ph + a_cdm


def backscattering(chl: float, wavelength_nm) -> np.ndarray:
    """Total backscattering b_b (1/m): sea water's half of b_w plus the particles'."""
    c = CASE1
    lam = np.asarray(wavelength_nm, np.float64)
    b_bw = 0.5 * c.b_w_500 * (lam / 500.0) ** -c.b_w_exponent
    lg = np.log10(chl)
    v = 0.5 * (lg - 0.3) if chl < 2.0 else 0.0
    b_bp = (0.002 + 0.01 * (0.5 - 0.25 * lg) * (lam / 550.0) ** v) * 0.416 * chl**0.766
    return b_bw + b_bp


def subsurface_rrs(chl: float, wavelength_nm) -> np.ndarray:
    """r_rs just below the surface, sr^-1 (Lee et al. 2002)."""
    bb = backscattering(chl, wavelength_nm)
    u = bb / (absorption(chl, wavelength_nm) + bb)
    return CASE1.g1 * u + CASE1.g2 * u * u


def remote_sensing_reflectance(chl: float, wavelength_nm) -> np.ndarray:
    """R_rs = L_w / E_d just above the surface, sr^-1 (sun near the zenith, nadir view)."""
    r = subsurface_rrs(chl, wavelength_nm)
    return CASE1.zeta * r / (1.0 - CASE1.gamma * r)


def binned(fn, chl: float) -> np.ndarray:
    """``fn(chl, wavelengths)`` averaged over each of the sky's BIN_COUNT bins (1 nm steps)."""
    fine = bins.FIRST_EDGE_NM + np.arange(bins.BIN_COUNT * int(bins.BIN_NM)) + 0.5
    return np.asarray(fn(chl, fine)).reshape(bins.BIN_COUNT, -1).mean(axis=1)
