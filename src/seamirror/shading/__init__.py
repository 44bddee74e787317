"""NumPy twins of the modern pipeline's per-pixel shading (``gl/shaders/glint.glsl``,
``filtering.glsl``, ``modern_shade.glsl``): slope moments and the variance they leave,
the sun's facet lobe, footprint and sky filtering, the water body. No GL here."""
