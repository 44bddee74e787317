"""Each limit and constant has one source (constants.py): no copy of it elsewhere in src/ that
could drift from it, and no module citing a design document that is not in the repository."""

from __future__ import annotations

import re
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src" / "seamirror"
# literals that must appear only in constants.py
LITERALS = [r"\b16384\b", r"\b8192\b", r"\b0\.533\b", r"\b0\.5332\b", r"\b9\.80665\b",
            r"\b1\.333\b"]


def test_limits_and_constants_have_one_source():
    offenders = []
    for f in SRC.rglob("*.py"):
        if f.name == "constants.py":
            continue
        for i, line in enumerate(f.read_text().splitlines(), 1):
            if any(re.search(p, line) for p in LITERALS):
                offenders.append(f"{f.relative_to(SRC)}:{i}: {line.strip()}")
    assert not offenders, "\n".join(offenders)


def test_no_module_cites_a_document_outside_the_repository():
    root = SRC.parents[1]
    for f in [*SRC.rglob("*.py"), *(root / "tests").rglob("*.py"), *(SRC / "gl").rglob("*.*")]:
        if f.suffix in (".py", ".glsl", ".vert", ".frag") and f.name != "test_one_source.py":
            assert "DESIGN" not in f.read_text(), f
    assert (root / "docs" / "conventions.md").exists()


def test_production_never_imports_the_reference_code():
    for f in SRC.rglob("*.py"):
        rel = f.relative_to(SRC)
        if rel.parts[0] == "testing" or rel.as_posix() in ("vertex/stage.py", "waves/sines.py"):
            continue  # the reference package itself, and the aliases of its old names
        text = f.read_text()
        assert "testing" not in [w.strip(".") for w in re.findall(r"from ([\w.]+) import", text)
                                 for w in w.split(".")], rel
