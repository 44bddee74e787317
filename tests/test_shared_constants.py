"""One source for the constants GLSL shares with Python (gl/shared.py): every shader that uses
one keeps its default only inside ``#ifndef NAME`` / ``#endif``, equal to the Python value; the
loader injects the Python values; and every shader file is valid GLSL on its own."""

from __future__ import annotations

import re
import shutil
import subprocess
from importlib import resources

import numpy as np
import pytest

from gltwin import evaluate
from seamirror.gl import shaders
from seamirror.gl.shared import SHARED, define_lines, glsl_literal

SHADER_DIR = resources.files("seamirror.gl").joinpath("shaders")
FILES = sorted(p.name for p in SHADER_DIR.iterdir() if p.name.endswith((".glsl", ".vert", ".frag")))
# a library that uses its includer's declarations (its header says which): compiled through them
NEEDS_INCLUDER = {"sky_radiance.glsl", "grid.glsl", "grid_slope.glsl"}
_DEFINE = re.compile(r"^\s*#\s*define\s+(\w+)\b(.*)$")
_FLOAT = re.compile(r"(?<![\w.])(\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?(?![\w.])")


def _code(text: str) -> list[str]:
    """The lines of a shader with // and /* */ comments blanked (line numbers kept)."""
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    return [line.split("//", 1)[0].rstrip() for line in text.split("\n")]


def _read(name: str) -> list[str]:
    return _code(SHADER_DIR.joinpath(name).read_text())


def shared_definitions(lines: list[str]) -> tuple[dict[str, str], list[str]]:
    """name -> default text of each shared constant a shader defines, and the offences: a
    definition outside its own ``#ifndef`` guard, or the name declared as a variable."""
    found: dict[str, str] = {}
    bad: list[str] = []
    for i, line in enumerate(lines):
        m = _DEFINE.match(line)
        if m and m.group(1) in SHARED:
            name = m.group(1)
            guarded = (
                0 < i < len(lines) - 1
                and lines[i - 1].split() == ["#ifndef", name]
                and lines[i + 1].strip() == "#endif"
            )
            if not guarded:
                bad.append(f"line {i + 1}: #define {name} outside #ifndef {name} ... #endif")
            found[name] = m.group(2).strip()
        for name in SHARED:
            if re.search(rf"\b(?:const|uniform)\b(?:\s+\w+)+?\s+{name}\s*[=;\[]", line) or re.match(
                rf"\s*#\s*undef\s+{name}\b", line
            ):
                bad.append(f"line {i + 1}: {name} declared in GLSL: {line.strip()}")
    return found, bad


def _same(text: str, value: int | float) -> bool:
    if isinstance(value, int):
        return re.fullmatch(r"-?\d+", text) is not None and int(text) == value
    return (
        re.fullmatch(r"-?(\d+\.\d*|\.\d+)([eE][+-]?\d+)?", text) is not None
        and float(text) == value
    )


@pytest.mark.parametrize("name", FILES)
def test_shared_constants_are_guarded_defaults_equal_to_python(name):
    found, bad = shared_definitions(_read(name))
    bad += [
        f"{k}: default {v} differs from the Python value {glsl_literal(SHARED[k])}"
        for k, v in found.items()
        if not _same(v, SHARED[k])
    ]
    assert not bad, f"{name}:\n" + "\n".join(bad)


def test_the_checker_catches_an_unguarded_or_drifted_definition():
    _, bad = shared_definitions(_code("#define MAX_BANDS 8\nuniform vec2 u[MAX_BANDS];"))
    assert bad and "outside #ifndef" in bad[0]
    found, bad = shared_definitions(_code("#ifndef PI\n#define PI 3.14159\n#endif"))
    assert not bad and not _same(found["PI"], SHARED["PI"])
    _, bad = shared_definitions(_code("const float PI = 3.141592653589793;"))
    assert bad
    _, bad = shared_definitions(_code("#ifndef PI\n#define PI 3.141592653589793\n#endif"))
    assert not bad


@pytest.mark.parametrize("name", FILES)
def test_a_shader_using_a_shared_constant_carries_its_default(name):
    # what the file (with its includes) uses, it defines: so the file alone compiles
    text = "\n".join(_code(shaders.standalone(name)))
    for const in SHARED:
        if re.search(rf"\b{const}\b", text):
            assert f"#ifndef {const}" in text, f"{name} uses {const} without a default"


def test_every_shared_constant_is_used_by_a_shader():
    used = {
        c
        for f in FILES
        for c in SHARED
        if any(
            re.search(rf"\b{c}\b", line) and not _DEFINE.match(line) and "#ifndef" not in line
            for line in _read(f)
        )
    }
    assert used == set(SHARED), f"shared but unused: {sorted(set(SHARED) - used)}"


def test_no_shader_spells_a_shared_value_as_a_literal():
    # a literal copy of a shared float (outside its default) is a twin that can drift; whole
    # numbers (4.0, 255.0, ...) are too common to tell apart and are left out
    values = {
        k: np.float32(v)
        for k, v in SHARED.items()
        if isinstance(v, float) and not float(v).is_integer()
    }
    offenders = []
    for f in FILES:
        for i, line in enumerate(_read(f), 1):
            if _DEFINE.match(line):
                continue
            for m in _FLOAT.finditer(line):
                for k, v in values.items():
                    if np.float32(float(m.group(0))) == v:
                        offenders.append(f"{f}:{i}: {m.group(0)} is {k}")
    assert not offenders, "\n".join(offenders)


def test_the_loader_injects_the_python_values_ahead_of_the_file():
    text = shaders.source("sea.vert")
    head = text[: text.index("#line")]
    assert head.startswith("#version 330 core\n")
    for k, v in SHARED.items():
        assert f"#define {k} {glsl_literal(v)}\n" in head
    assert head.index("#define MIN_GAIN") < text.index("#ifndef MIN_GAIN")


def test_glsl_literals_keep_the_python_type():
    assert glsl_literal(8) == "8" and glsl_literal(4.0) == "4.0" and glsl_literal(1e-7) == "1e-07"
    assert float(glsl_literal(np.pi)) == np.pi
    with pytest.raises(TypeError):
        glsl_literal(True)
    with pytest.raises(ValueError):
        glsl_literal(float("nan"))
    assert define_lines({"A": 2, "B": "x + 1"}) == "#define A 2\n#define B x + 1\n"


@pytest.mark.gl
def test_the_injected_value_wins_over_the_files_default(ctx, monkeypatch):
    out = evaluate(
        ctx,
        "return vec4(MIN_GAIN, TWO_PI, float(MAX_BANDS), a.x);",
        np.zeros((1, 4)),
        includes=("stage.glsl",),
        prelude="#ifndef TWO_PI\n#define TWO_PI 0.0\n#endif",
    )
    assert np.allclose(out[0, :3], [SHARED["MIN_GAIN"], SHARED["TWO_PI"], SHARED["MAX_BANDS"]])
    monkeypatch.setitem(SHARED, "MIN_GAIN", 0.125)
    out = evaluate(ctx, "return vec4(MIN_GAIN) + a;", np.zeros((1, 4)), includes=("stage.glsl",))
    assert out[0, 0] == np.float32(0.125)


GLSLANG = shutil.which("glslangValidator")


@pytest.mark.slow
@pytest.mark.skipif(GLSLANG is None, reason="glslangValidator (Debian glslang-tools) missing")
@pytest.mark.parametrize("name", FILES)
def test_every_shader_file_compiles_alone(name):
    # Khronos' reference front end, stricter than Mesa (it refuses, e.g., a line continuation,
    # which GLSL 3.30 lacks): the file with its includes and its own defaults, nothing injected
    if name in NEEDS_INCLUDER:
        users = [f for f in FILES if f'#include "{name}"' in SHADER_DIR.joinpath(f).read_text()]
        assert users, f"{name} is included by no shader"
        pytest.skip(f"{name} uses its includer's declarations; compiled through {users}")
    text = shaders.standalone(name)
    if name.endswith(".glsl"):
        text += "\nvoid main() {}\n"  # a library: its functions compiled in an empty stage
    stage = "vert" if name.endswith(".vert") else "frag"
    r = subprocess.run(
        [GLSLANG, "--stdin", "-S", stage], input=text, capture_output=True, text=True, timeout=60
    )
    assert r.returncode == 0, shaders.locate_errors(r.stdout + r.stderr)
