"""The bytes of a fixed set of outputs, recorded before a refactor and checked after it.

    python scripts/golden.py record [FILE]   # render every case, write their SHA-256s
    python scripts/golden.py check [FILE]    # render again, exit 1 on any difference
    python scripts/golden.py check --no-foam  # the same with the whitecaps off (render cases)
    python scripts/golden.py check --seed-air  # ... with a flat Earth and no aerial perspective

Every pipeline, both built-in skies, an HDRI (a synthetic panorama made here, so the case
needs no file from outside), the classic passes, the wave tiles and both map formats. Bytes
depend on the GL driver, so the record names the renderer it was made on and ``check`` refuses
another. A refactor that moves code must leave every hash as it was.
"""

from __future__ import annotations

import hashlib
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

DEFAULT = Path(__file__).with_name("golden.json")
SMALL = ["--size", "160x90"]
CASES: dict[str, list[str]] = {
    "render_modern.png": ["render", *SMALL],
    "render_modern.exr": ["render", *SMALL],
    "render_classic.png": ["render", "--pipeline", "classic", *SMALL],
    "render_phong.png": ["render", "--pipeline", "phong", *SMALL],
    "render_spheremap.png": ["render", "--pipeline", "spheremap", *SMALL],
    "render_reference.png": ["render", "--pipeline", "reference", "--size", "64x36", "--spp", "4"],
    "render_preetham.png": ["render", "--sky", "preetham", *SMALL],
    "render_night.png": [
        "render",
        "--time",
        "2026-03-03T22:00:00Z",
        "--lat",
        "50",
        "--lon",
        "0",
        *SMALL,
    ],
    "render_modern_variance.exr": ["render", "--debug-view", "variance", *SMALL],
    "render_classic_fresnel.png": [
        "render",
        "--pipeline",
        "classic",
        "--debug-view",
        "fresnel",
        *SMALL,
    ],
    "render_hdri.png": ["render", "--env", "{tmp}/hdri_map.exr", *SMALL],
    "hdri_map.exr": ["envmap", "--from", "{tmp}/panorama.exr", "--size", "128", "--quiet"],
    "envmap_atmosphere.exr": ["envmap", "--size", "128", "--quiet"],
    "envmap_preetham.png": ["envmap", "--sky", "preetham", "--size", "128", "--quiet"],
    "passes": ["passes", *SMALL],
    "waves": ["waves", "--size", "32", "--frames", "2", "--quiet"],
}
ORDER = ["hdri_map.exr", *[k for k in CASES if k != "hdri_map.exr"]]


def _panorama(path: Path) -> None:
    # a blue-to-white sky over a grey sea with one bright compact sun, 256x128
    import OpenImageIO as oiio

    h, w = 128, 256
    el = 90.0 - 180.0 * (np.arange(h) + 0.5) / h
    az = ((np.arange(w) + 0.5) / w - 0.5) * 360.0
    sky = np.where(
        el[:, None, None] > 0,
        np.array([0.3, 0.5, 1.0]) * (1 + np.cos(np.radians(el))[:, None, None]),
        0.1,
    )
    img = np.broadcast_to(sky, (h, w, 3)).astype(np.float32).copy()
    d = np.hypot(el[:, None] - 20.0, (az[None, :] - 30.0) * math.cos(math.radians(20)))
    img[d < 1.2] = 4000.0
    out = oiio.ImageOutput.create(str(path))
    out.open(str(path), oiio.ImageSpec(w, h, 3, "float"))
    out.write_image(img)
    out.close()


# an output folder's record of what seamirror wrote (the folder rule): bookkeeping holding the
# outputs' own SHA-256s, not an output
RECORD = ".seamirror-manifest.json"


def _digest(path: Path) -> dict[str, str]:
    files = (
        sorted(p for p in path.rglob("*") if p.is_file() and p.name != RECORD)
        if path.is_dir()
        else [path]
    )
    return {
        str(p.relative_to(path) if path.is_dir() else p.name): hashlib.sha256(
            p.read_bytes()
        ).hexdigest()
        for p in files
    }


def _renderer() -> str:
    from seamirror.gl.context import get_context

    return get_context().info["GL_RENDERER"]


def run_all(extra: tuple[str, ...] = ()) -> dict[str, dict[str, str]]:
    """Every case's SHA-256; ``extra`` options go to every ``render`` case (``--no-foam``)."""
    out: dict[str, dict[str, str]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        _panorama(Path(tmp) / "panorama.exr")
        for name in ORDER:
            target = Path(tmp) / name
            args = [a.format(tmp=tmp) for a in CASES[name]] + ["-o", str(target)]
            if args[0] == "render":
                args += list(extra)
            subprocess.run(
                [sys.executable, "-m", "seamirror", *args], check=True, stdout=subprocess.DEVNULL
            )
            out[name] = _digest(target)
    return out


def main(argv: list[str]) -> int:
    # --no-foam: the whitecaps off, so a record made before them still checks the pure mirror;
    # --seed-air: a flat Earth without aerial perspective (issue 16's switches), the same
    extra = tuple(a for a in argv if a == "--no-foam")
    if "--seed-air" in argv:
        extra += ("--earth", "flat", "--no-aerial")
    argv = [a for a in argv if a not in ("--no-foam", "--seed-air")]
    mode = argv[0] if argv else "check"
    path = Path(argv[1]) if len(argv) > 1 else DEFAULT
    got = {"renderer": _renderer(), "outputs": run_all(extra)}
    if mode == "record":
        path.write_text(json.dumps(got, indent=1, sort_keys=True) + "\n")
        print(f"recorded {len(got['outputs'])} outputs to {path}")
        return 0
    want = json.loads(path.read_text())
    if want["renderer"] != got["renderer"]:
        print(f"recorded on {want['renderer']!r}, this is {got['renderer']!r}: not comparable")
        return 2
    bad = [k for k in want["outputs"] if want["outputs"][k] != got["outputs"].get(k)]
    for k in bad:
        print(f"DIFFERS: {k}")
    print(f"{len(want['outputs']) - len(bad)}/{len(want['outputs'])} outputs identical")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
