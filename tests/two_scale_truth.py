"""The two-scale glint's shadowing factor by brute force (independent of the sigma points of
shading/two_scale.py): the patch slope on a fine grid over its Gaussian given the glint facet's
slope, a ripple facet's Smith factor at the sun's and the eye's angles to the patch it rides on
(zero where either is behind it), times the longer filtered slopes' masking."""

from __future__ import annotations

import math

import numpy as np

from seamirror.shading.glint import facet_slope, smith_lambda


def _normal(g: np.ndarray, wind: np.ndarray) -> np.ndarray:
    across = np.array([-wind[1], wind[0]])
    s = g[..., :1] * wind + g[..., 1:] * across
    n = np.concatenate([-s, np.ones(s.shape[:-1] + (1,))], axis=-1)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def _lambda(mu, w_dir, wind, var):
    across = np.array([-wind[1], wind[0]])
    rho = math.hypot(w_dir[0], w_dir[1])
    a = np.array([w_dir[:2] @ wind, w_dir[:2] @ across]) / rho
    s2 = float(a * a @ var)
    mu = np.maximum(mu, 1e-9)
    return smith_lambda(mu / np.sqrt(2 * s2 * (1 - mu * mu)))


def integral_shadowing(sun, eye, wind, mean, var, residual, n: int = 161) -> float:
    sun, eye = np.asarray(sun, float), np.asarray(eye, float)
    wind, mean = np.asarray(wind, float), np.asarray(mean, float)
    var, residual = np.asarray(var, float), np.asarray(residual, float)
    big = var - residual
    zeta = facet_slope(sun, eye, wind)
    share = big / (big + residual)
    g0, sd = mean + share * (zeta - mean), np.sqrt(big * residual / (big + residual))
    x = np.linspace(-6.0, 6.0, n)
    gu, gc = np.meshgrid(g0[0] + x * sd[0], g0[1] + x * sd[1], indexing="ij")
    w = np.exp(-0.5 * (x[:, None] ** 2 + x[None, :] ** 2))
    nrm = _normal(np.stack([gu, gc], -1), wind)
    mv, ml = nrm @ eye, nrm @ sun
    lv, ll = _lambda(mv, eye, wind, residual), _lambda(ml, sun, wind, residual)
    f = np.where((mv > 0) & (ml > 0), 1.0 / (1 + lv + ll), 0.0)
    mn = max(float(_normal(mean, wind) @ eye), 0.0)
    gb = 1.0 / (1.0 + float(_lambda(np.array(mn), eye, wind, big)))
    return float((w * f).sum() / w.sum() * gb)
