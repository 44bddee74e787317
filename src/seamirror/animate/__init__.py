"""Clips of the sea: frame plans (``clip``), camera and sun paths (``path``), video and image
folder sinks (``sinks``) and the render loop that feeds them (``render``)."""
