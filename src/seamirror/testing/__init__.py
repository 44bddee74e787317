"""Reference code the tests compare production against: NumPy twins of the shaders, closed-form
waves, alternative formulas. Production never imports this package (a test checks it)."""
