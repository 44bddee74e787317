"""The reference renderer: what the sea of a scene looks like, computed slowly and checked.

How close to exact it is, and why:

* **The surface.** Every mode the wave model holds at time t: each geometry cascade's lattice
  modes (choppy displacement included) and the bump tile's. An FFT tile is exact at its grid
  points; zero-padding its spectrum gives the same modes exactly on a grid 2x finer (cascades)
  or 4x finer (bump). Between grid points the tracer reads the bilinear interpolant of those
  exact samples: a mode of wavenumber k sampled every dx loses at most (k dx)^2 / 8 of its
  amplitude, so the worst mode errs by 0.75 % (cascades) and 7.7 % (the bump's Nyquist wave);
  weighted by the spectrum, 0.4 % of the height and 0.4 % (geometry) / 2.6 % (bump) of the
  slope (``surface.interpolation_error``). Choppy displacement is inverted by three fixed-point
  steps x0 <- x - lam D(x0): at 7 m/s the height then errs by at most 2 mm (RMS 0.06 mm).
  Slopes finer than the bump tile (the spectrum's ``mss_residual``) are not geometry: they are
  a Gaussian facet lobe about the hit normal (isotropic, variance mss_residual / 2 per axis).
* **The first hit.** Each band c of the interpolant has exact bounds max|h_c| = A_c and
  max|grad h_c| = L_c (a bilinear cell's extremes sit at its corners; choppy bands' slopes are
  multiplied by the bound on |dx0/dx| of the iterate). Along a ray, band c changes by at most
  min(2 A_c, L_c |d_xy| s) over a step s, so the largest s keeping the ray above the surface is
  known from the gap f alone; such steps provably never cross the surface. Near the surface
  (f within 20 eps, eps = 0.5 mm + 1e-4 x distance) those steps only creep, so they are
  stretched four-fold until one lands below, and that step is bisected (8 halvings) to the
  crossing. The first hit can therefore be missed only by a crest that pokes through the ray
  by less than ~60 eps within one stretched step (4 cm at 1 m, 6 m at 1 km, where a pixel
  spans tens of metres of sea); against a strict march with eps / 100 the image differs by mean
  FLIP 0.003. Reflected rays are marched the same way (32 steps at most): those that hit the
  sea again read the below-horizon band, as do those that leave downward.
* **The light.** Exact unpolarised Fresnel at the hit normal; the sky by direction from the
  linear polar map (bilinear, the band below the horizon); the built-in sky's sun as its true
  0.533 deg disc at its true radiance (a mirror facet reflects the disc itself; with residual
  slopes, the Cox-Munk lobe E F(h.s) p(zeta) / (4 cos theta_v cos^4 beta) with Smith's
  shadowing, p widened by the disc's own spread); the sky through the residual lobe by drawing
  one facet slope a ray; the water body (1 - F) W with W = albedo x the sky's cosine-weighted
  mean radiance. Not modelled: the sun's shadowing by waves, multiple sea bounces beyond the
  first reflection, light under the surface beyond W, foam.
* **The pixel.** ``spp`` rays a pixel, stratified (the most square nx x ny = spp grid) and
  jittered within each stratum: a box filter. All rays of a frame see one instant.

``surface`` holds the sea as exact samples and its NumPy twin; ``tracer`` the GL side (the
shader is ``gl/shaders/reference.frag``); ``pipelines/reference.py`` the pipeline.
"""
