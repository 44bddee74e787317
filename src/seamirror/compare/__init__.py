"""``seamirror compare``: every pipeline against the reference over a fixed suite of scenes.

``suite`` holds the scenes, ``metrics`` FLIP and PSNR, ``glitter`` the slope variance recovered
from each pipeline's sun glitter, ``sheet`` the contact sheet, ``report`` quality.json and
quality.md, ``run`` puts them together into one atomically written folder.
"""
