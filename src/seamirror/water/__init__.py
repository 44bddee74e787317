"""The water body's own light: case-1 ocean colour from inherent optics (``optics``), lit by
the sun and sky through the surface (``lighting``), and the scene's choice of model
(``model``)."""
