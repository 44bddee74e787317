"""The interactive viewer (``seamirror view``): a GLFW window through moderngl-window, a fly
camera (``flycam``), the key map (``keymap``), the heads-up text (``hud``), background rebuilds
(``rebuild``), scripted input (``script``) and the window app itself (``app``)."""
