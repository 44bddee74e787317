"""The documentation's generated pages, built from the code and the committed data at build time.

Nothing here is retyped: the CLI reference is the argparse parser ``seamirror.cli`` builds, the
scene reference the dataclasses of ``seamirror.scene`` (their field comments read from the
source with tokenize, their ranges from the comparisons in each ``validate``), the API
reference every module found by walking the package, and the validation and performance pages
the JSON that ``seamirror compare`` and ``seamirror bench --json`` wrote (docs/data/). Used by
docs/hooks.py (mkdocs) and scripts/readme_tables.py (README's headline table).
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import inspect
import io
import json
import os
import re
import textwrap
import tokenize
import typing
from collections.abc import Iterator
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "data"
FULL_COMPARE = "`--size 320x180 --spp 64`"  # about 15 min on an idle 2-core VM
RULE = re.compile(r"^-{2,}|-{3,}$")  # a comment that rules off a group of fields
UNITS = {
    "_m": "m",
    "_km": "km",
    "_deg": "°",
    "_s": "s",
    "_ms": "ms",
    "_utc": "ISO-8601 UTC",
    "_lx": "lx",
    "_k": "K",
}


def _cell(text: object) -> str:
    """Text for a Markdown table cell: newlines folded, pipes escaped outside code spans
    (inside them the table extension keeps a pipe, and would show the backslash)."""
    parts = " ".join(str(text).split()).split("`")
    return "`".join(p if i % 2 else p.replace("|", "\\|") for i, p in enumerate(parts))


# -- CLI ---------------------------------------------------------------------------------------
def _subparsers(parser: argparse.ArgumentParser) -> Iterator[tuple[str, argparse.ArgumentParser]]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            yield from action.choices.items()


def _option_row(parser: argparse.ArgumentParser, action: argparse.Action) -> str | None:
    if action.help == argparse.SUPPRESS or isinstance(action, argparse._HelpAction):
        return None
    names = ", ".join(f"`{s}`" for s in action.option_strings) or f"`{action.dest}`"
    if action.choices is not None and not isinstance(action, argparse._SubParsersAction):
        value = " \\| ".join(f"`{c}`" for c in action.choices)
    elif action.nargs == 0:
        value = ""
    else:
        value = f"`{action.metavar or action.dest.upper()}`"
    formatter = parser._get_formatter()
    helptext = formatter._expand_help(action) if action.help else ""
    required = " (required)" if action.required and action.option_strings else ""
    return f"| {names} | {value} | {_cell(helptext)}{required} |"


def cli_reference() -> str:
    """docs/reference/cli.md: every command's usage, description and options."""
    os.environ["COLUMNS"] = "100"  # argparse wraps usage lines to the terminal's width
    from seamirror.cli import build_parser

    top = build_parser()
    out = [
        "# Command-line reference",
        "",
        "Generated when the site is built from the parser `seamirror.cli.build_parser()` "
        "makes, so it is the help text `seamirror COMMAND --help` prints.",
        "",
        "```text",
        top.format_usage().strip(),
        "```",
        "",
        top.description or "",
        "",
    ]
    for name, sub in _subparsers(top):
        out += [f"## `seamirror {name}`", "", "```text", sub.format_usage().strip(), "```", ""]
        if sub.description:
            out += [sub.description, ""]
        rows = [r for a in sub._actions if (r := _option_row(sub, a)) is not None]
        if rows:
            out += ["| option | value | meaning |", "|---|---|---|", *rows, ""]
    return "\n".join(out)


# -- scene files -------------------------------------------------------------------------------
def field_comments(cls: type) -> dict[str, str]:
    """Field name -> its comment in the class's source: the comment at the end of the field's
    line, after the comment lines directly above it."""
    source = textwrap.dedent(inspect.getsource(cls))
    lines = source.splitlines()
    comments: dict[int, str] = {}
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type == tokenize.COMMENT:
            comments[tok.start[0]] = tok.string.lstrip("#").strip()
    body = ast.parse(source).body[0]
    assert isinstance(body, ast.ClassDef)
    out: dict[str, str] = {}
    for node in body.body:
        if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            above: list[str] = []
            n = node.lineno - 1
            while n in comments and lines[n - 1].lstrip().startswith("#"):
                if not RULE.match(comments[n]):  # a "-- section ---" rule titles a group
                    above.insert(0, comments[n])
                n -= 1
            end = node.end_lineno or node.lineno
            trailing = [comments[i] for i in range(node.lineno, end + 1) if i in comments]
            out[node.target.id] = " ".join(above + trailing)
    return out


def _type_name(tp: object) -> str:
    text = tp.__name__ if isinstance(tp, type) else str(tp)
    text = re.sub(r"\b(?:[a-z_]+\.)+([A-Z]\w*)", r"\1", text)  # seamirror.scene.Swell -> Swell
    return text.replace("typing.", "").replace("NoneType", "None")


def _bound(node: ast.expr, names: dict[str, object]) -> str:
    """A comparison's bound as text: evaluated where it is a constant expression of the
    module's names (LIMITS.image_edge -> 16384), else as written."""
    try:
        value = eval(compile(ast.Expression(node), "<bound>", "eval"), dict(names))  # noqa: S307
    except Exception:
        return ast.unparse(node)
    if isinstance(value, tuple | list | frozenset | set):
        return ", ".join(str(v) for v in value)
    return f"{value:g}" if isinstance(value, float) else str(value)


def field_ranges(cls: type) -> dict[str, str]:
    """Field name -> the range its ``validate`` method checks, read from the comparisons that
    involve ``self.<field>`` (``lo <= self.x <= hi``, ``self.x not in CHOICES``, a comprehension
    over ``self.x``); a bound that names the module's constants is evaluated."""
    func = getattr(cls, "validate", None)
    if func is None:
        return {}
    module = inspect.getmodule(cls)
    names: dict[str, object] = dict(vars(module)) if module else {}
    tree = ast.parse(textwrap.dedent(inspect.getsource(func)))
    for node in ast.walk(tree):  # simple local names: edge = LIMITS.image_edge, lo, hi = ...
        if isinstance(node, ast.Assign) and len(node.targets) == 1:
            t = node.targets[0]
            pairs = (
                zip(t.elts, node.value.elts, strict=False)
                if isinstance(t, ast.Tuple) and isinstance(node.value, ast.Tuple)
                else [(t, node.value)]
            )
            for target, value in pairs:
                if isinstance(target, ast.Name):
                    try:
                        names[target.id] = eval(
                            compile(ast.Expression(value), "<l>", "eval"), dict(names)
                        )  # noqa: S307
                    except Exception:
                        pass

    def field_of(node: ast.expr) -> str | None:
        if (
            isinstance(node, ast.Attribute)
            and isinstance(node.value, ast.Name)
            and node.value.id == "self"
        ):
            return node.attr
        return None

    def element(node: ast.expr) -> tuple[str | None, str]:
        """(field, "[i] ") for ``self.x[i]``, (field, "") for ``self.x``."""
        if isinstance(node, ast.Subscript) and isinstance(node.slice, ast.Constant):
            return field_of(node.value), f"[{node.slice.value}] "
        return field_of(node), ""

    loops: dict[str, str] = {}  # comprehension variable -> field it runs over
    for node in ast.walk(tree):
        if isinstance(node, ast.comprehension) and isinstance(node.target, ast.Name):
            f = field_of(node.iter)
            if f:
                loops[node.target.id] = f
    out: dict[str, list[str]] = {}
    ops = {ast.Lt: "<", ast.LtE: "≤", ast.Gt: ">", ast.GtE: "≥"}
    for node in ast.walk(tree):
        if not isinstance(node, ast.Compare):
            continue
        items = [node.left, *node.comparators]
        for i, item in enumerate(items):
            f, each = element(item)
            if f is None and isinstance(item, ast.Name) and item.id in loops:
                f, each = loops[item.id], "each "
            if f is None:
                continue
            if len(node.ops) == 2 and i == 1 and all(type(o) in ops for o in node.ops):
                lo, hi = items[0], items[2]
                left = "[" if isinstance(node.ops[0], ast.LtE) else "("
                right = "]" if isinstance(node.ops[1], ast.LtE) else ")"
                text = f"{each}{left}{_bound(lo, names)}, {_bound(hi, names)}{right}"
            elif len(node.ops) == 1 and isinstance(node.ops[0], ast.NotIn) and i == 0:
                text = f"one of {_bound(items[1], names)}"
            elif len(node.ops) == 1 and type(node.ops[0]) in ops and i == 0:
                text = f"{each}{ops[type(node.ops[0])]} {_bound(items[1], names)}"
            else:
                continue
            out.setdefault(f, [])
            if text not in out[f]:
                out[f].append(text)
    return {k: "; ".join(f"`{x}`" for x in v) for k, v in out.items()}


def _default(f: dataclasses.Field) -> str:
    if f.default is not dataclasses.MISSING:
        value = f.default
    elif f.default_factory is not dataclasses.MISSING:
        value = f.default_factory()
    else:
        return "(required)"
    if value is None:
        return "none (leave it out)"
    if isinstance(value, str):
        return f'`"{value}"`'
    if isinstance(value, bool):
        return f"`{str(value).lower()}`"
    if isinstance(value, tuple):
        return "`[" + ", ".join(str(v) for v in value) + "]`"
    return f"`{value}`"


def unit_of(name: str) -> str:
    """The unit a field name's suffix states (``fov_deg`` -> °), or an empty string."""
    for suffix, unit in sorted(UNITS.items(), key=lambda kv: -len(kv[0])):
        if name.endswith(suffix):
            return unit
    return ""


def _table(heading: str, cls: type) -> list[str]:
    out = [heading, ""]
    if cls.__doc__ and not cls.__doc__.startswith(cls.__name__ + "("):
        out += [inspect.cleandoc(cls.__doc__), ""]
    comments, ranges = field_comments(cls), field_ranges(cls)
    types = typing.get_type_hints(cls)
    out += ["| key | type | unit | range | default | meaning |", "|---|---|---|---|---|---|"]
    for f in dataclasses.fields(cls):
        out.append(
            f"| `{f.name}` | {_cell('`' + _type_name(types[f.name]) + '`')} | "
            f"{unit_of(f.name)} | {_cell(ranges.get(f.name, ''))} | "
            f"{_cell(_default(f))} | {_cell(comments.get(f.name, ''))} |"
        )
    return [*out, ""]


def _nested(cls: type) -> list[tuple[str, type]]:
    """(field, dataclass) for each field of ``cls`` that holds dataclasses (tuple[Swell, ...])."""
    out = []
    for name, tp in typing.get_type_hints(cls).items():
        inner = [a for a in typing.get_args(tp) if dataclasses.is_dataclass(a)]
        if inner and isinstance(inner[0], type):
            out.append((name, inner[0]))
    return out


def scene_reference() -> str:
    """docs/reference/scene.md: every table and key of a scene file."""
    from seamirror import scene as scene_module

    top = scene_module.Scene
    out = [
        "# Scene-file reference",
        "",
        "A scene file is TOML with one table per part of `seamirror.Scene`; every key is "
        "optional and unknown tables or keys are errors. Generated when the site is built "
        "from the dataclasses in `seamirror.scene`: the comment is the one beside the field "
        "in the source, the unit comes from the name's suffix (`_m`, `_deg`, `_s`, ...), the "
        "range from the checks in the part's `validate` (more checks, such as types and "
        "finiteness, apply to every field).",
        "",
    ]
    hints = typing.get_type_hints(top)
    for part in dataclasses.fields(top):
        out += _table(f"## `[{part.name}]`", hints[part.name])
        for f, inner in _nested(hints[part.name]):  # [[sea.swell]]: a list of tables
            out += _table(f"### `[[{part.name}.{f}]]`", inner)
    example = ["```toml"]
    for part in dataclasses.fields(top):
        example.append(f"[{part.name}]")
        for f in dataclasses.fields(hints[part.name])[:2]:
            d = _default(f).strip("`")
            if not d.startswith(("none", "(")):
                example.append(f"{f.name} = {d}")
    out += [
        "## Example",
        "",
        "The first keys of each table at their defaults:",
        "",
        *example,
        "```",
        "",
    ]
    return "\n".join(out)


# -- API ---------------------------------------------------------------------------------------
def package_modules(package: str = "seamirror") -> dict[str, list[str]]:
    """Group -> module names, found by walking the package's folder (no import): a group per
    top-level module or subpackage, so modules may move between packages freely."""
    import importlib.util

    spec = importlib.util.find_spec(package)
    assert spec is not None and spec.submodule_search_locations
    base = Path(next(iter(spec.submodule_search_locations)))
    groups: dict[str, list[str]] = {}
    for path in sorted(base.rglob("*.py")):
        rel = path.relative_to(base).with_suffix("")
        parts = list(rel.parts)
        if "__pycache__" in parts or any(p.startswith("_") and p != "__init__" for p in parts):
            continue
        if parts[-1] == "__init__":
            parts = parts[:-1]
        name = ".".join([package, *parts])
        group = parts[0] if parts else "seamirror"
        if len(parts) == 1 and not (base / parts[0]).is_dir():
            group = "modules"
        groups.setdefault(group, []).append(name)
    return groups


def api_pages() -> dict[str, str]:
    """reference/api/*.md: one page per group of modules, each a mkdocstrings block."""
    groups = package_modules()
    pages: dict[str, str] = {}
    index = [
        "# API reference",
        "",
        "Generated from the docstrings (mkdocstrings) of every module found by walking "
        "the package when the site is built. The everyday entry points are "
        "`seamirror.Scene`, `seamirror.load_scene`, `seamirror.render` and "
        "`seamirror.Session`: see [the Python API guide](../../guide/python-api.md).",
        "",
    ]
    for group, modules in groups.items():
        title = (
            "top-level modules"
            if group == "modules"
            else ("seamirror" if group == "seamirror" else f"seamirror.{group}")
        )
        body = [f"# {title}", ""]
        for m in modules:
            body += [f"::: {m}", "    options:", "      show_submodules: false", ""]
        pages[f"reference/api/{group}.md"] = "\n".join(body)
        index.append(f"- [{title}]({group}.md): " + ", ".join(f"`{m}`" for m in modules))
    pages["reference/api/index.md"] = "\n".join(index) + "\n"
    return pages


# -- measured figures --------------------------------------------------------------------------
def load(name: str) -> dict:
    return json.loads((DATA / name).read_text())


def _machine(m: dict) -> str:
    gl = m.get("gl") or {}
    text = (
        f"{m.get('cpus', '?')} CPUs ({m.get('cpu', '?')}), {gl.get('renderer', '?')}, "
        f"{gl.get('version', '')}, Python {m.get('python', '?')}"
    )
    if "load_average" in m:
        la = m["load_average"]
        text += f"; load average {la[0]:.2f} / {la[1]:.2f} / {la[2]:.2f} (1 / 5 / 15 min)"
    if "utc" in m:
        text += f", {m['utc']}"
    return text


def ground_truth(q: dict) -> str:
    """The pipeline quality.json measures the others against (its "reference" key)."""
    return str(q.get("reference", "reference"))


def quality_summary(q: dict) -> dict[str, dict]:
    """Per pipeline (the reference left out): mean FLIP, mean PSNR, median ms, worst scene."""
    acc: dict[str, dict[str, list]] = {}
    for s in q["scenes"]:
        for r in s["results"]:
            if r["pipeline"] == ground_truth(q):
                continue
            e = acc.setdefault(r["pipeline"], {"flip": [], "psnr": [], "ms": [], "scene": []})
            e["flip"].append(r["flip_mean"])
            e["psnr"].append(r["psnr"])
            e["ms"].append(r["ms"])
            e["scene"].append(s["name"])
    out = {}
    for p, e in acc.items():
        worst = max(range(len(e["flip"])), key=lambda i: e["flip"][i])
        out[p] = {
            "flip": sum(e["flip"]) / len(e["flip"]),
            "psnr": sum(e["psnr"]) / len(e["psnr"]),
            "worst": e["scene"][worst],
            "worst_flip": e["flip"][worst],
        }
    return dict(sorted(out.items(), key=lambda kv: kv[1]["flip"]))


def headline_table(q: dict, b: dict) -> str:
    """README's table: per pipeline, mean FLIP against the reference and the bench frame."""
    bench = {r["pipeline"]: r for r in b["results"]}
    first = b["results"][0]
    rows = [
        "| pipeline | mean FLIP vs reference (0 = identical) | mean PSNR | "
        f"frame at {first['width']}×{first['height']} (median) |",
        "|---|---:|---:|---:|",
    ]
    for p, e in quality_summary(q).items():
        ms = f"{bench[p]['ms_median']:.0f} ms" if p in bench else "offline"
        rows.append(f"| {p} | {e['flip']:.3f} | {e['psnr']:.1f} dB | {ms} |")
    gt = ground_truth(q)
    ref = [r["ms"] for s in q["scenes"] for r in s["results"] if r["pipeline"] == gt]
    rows.append(
        f"| {gt} | 0 | — | {min(ref) / 1e3:.0f}–{max(ref) / 1e3:.0f} s at "
        f"{q['size'].replace('x', '×')}, {q['spp']} rays a pixel |"
    )
    return "\n".join(rows)


def validation_page() -> str:
    q = load("quality.json")
    gt = ground_truth(q)
    pipelines = [r["pipeline"] for r in q["scenes"][0]["results"] if r["pipeline"] != gt]
    out = [
        "# Validation: every pipeline against the reference",
        "",
        f"Generated from `docs/data/quality.json`, written by `seamirror compare` at "
        f"{q['size'].replace('x', '×')} with {q['spp']} reference rays a pixel on "
        f"{q.get('machine', 'an unrecorded machine')}. To refresh it: "
        f"`seamirror compare -o compare --size {q['size']} --spp {q['spp']}`, then "
        "`cp compare/quality.json docs/data/` and `cp compare/compare_sheet.png docs/`, then "
        f"`python scripts/readme_tables.py` (the project's full settings are {FULL_COMPARE}; "
        "a smaller size or fewer rays make the reference noisier and every FLIP less exact). "
        "The frame times are those of that run, on a machine that may have been loaded: "
        "[performance](performance.md) says how to read timings.",
        "",
        "Each cell is the mean FLIP (NVIDIA ꟻLIP, LDR, 67 pixels a degree; 0 = identical) of "
        "a pipeline's 8-bit image against the reference's, then its PSNR and its frame time "
        "in that run; the last column is the reference's own time.",
        "",
    ]
    if q.get("suite"):
        out += [
            "| scene | what it shows |",
            "|---|---|",
            *(f"| `{k}` | {_cell(v)} |" for k, v in q["suite"].items()),
            "",
        ]
    out += [
        "| scene | " + " | ".join(pipelines) + " | reference |",
        "|---|" + "---:|" * (len(pipelines) + 1),
    ]
    for s in q["scenes"]:
        by = {r["pipeline"]: r for r in s["results"]}
        cells = [
            f"{by[p]['flip_mean']:.3f} ({by[p]['psnr']:.1f} dB, {by[p]['ms']:.0f} ms)"
            for p in pipelines
        ]
        ref = f"{by[gt]['ms'] / 1e3:.1f} s" if gt in by else "—"
        out.append(f"| `{s['name']}` | " + " | ".join(cells) + f" | {ref} |")
    summ = quality_summary(q)
    out += [
        "",
        "## Summary",
        "",
        "| pipeline | mean FLIP | mean PSNR | worst scene |",
        "|---|---:|---:|---|",
    ]
    out += [
        f"| {p} | {e['flip']:.3f} | {e['psnr']:.1f} dB | `{e['worst']}` ({e['worst_flip']:.3f}) |"
        for p, e in summ.items()
    ]
    out += ["", "Ranked best to worst by mean FLIP: " + ", ".join(summ) + ".", ""]
    regions = q.get("regions") or {}
    names: list[str] = []
    for per in regions.values():
        for vals in per.values():
            names += [k for k in vals if k not in names]
    for p in pipelines:
        rows = [
            f"| `{scene}` | "
            + " | ".join(
                f"{per[p][r]:.3f}" if per.get(p, {}).get(r) is not None else "—" for r in names
            )
            + " |"
            for scene, per in regions.items()
            if p in per
        ]
        if rows:
            out += [
                f'??? note "{p}: mean FLIP by region"',
                "",
                "    | scene | " + " | ".join(names) + " |",
                "    |---|" + "---:|" * len(names),
                *("    " + r for r in rows),
                "",
            ]
    g = q.get("glitter")
    if g:
        out += [
            "## Glitter against Cox & Munk",
            "",
            f"The slope variance recovered from each pipeline's sun glitter ({g['scene']}) "
            "by inverting the Cox–Munk glint formula pixel by pixel, against the sea's "
            f"`mss_total` = {g['mss_total']:.4f}:",
            "",
            "| pipeline | recovered mss | / mss_total |",
            "|---|---:|---:|",
            *(f"| {r['pipeline']} | {r['mss']:.4f} | {r['ratio']:.2f} |" for r in g["pipelines"]),
            "",
        ]
    c = q.get("convergence")
    if c:
        out += [
            f"Reference convergence: doubling the rays from {c['spp']} to {2 * c['spp']} a "
            f"pixel in `{c['scene']}` changes the image by mean FLIP {c['flip_mean']:.4f}.",
            "",
        ]
    else:
        out += [
            "This run did not measure the reference's convergence (`compare --convergence` does).",
            "",
        ]
    out += [
        "![Every pipeline against the reference](compare_sheet.png)",
        "",
        "*`compare_sheet.png` of the same run: per scene, the reference, each pipeline, then "
        "each pipeline's FLIP error map (magma: black = no visible difference).*",
        "",
    ]
    return "\n".join(out)


def _feature_costs(b: dict) -> list[str]:
    """What the weather, the sparkles and the air cost the modern frame: ratios to the frame
    without them, from the same alternating blocks of one run (``bench.frames.time_variants``)."""
    w, g, a = b.get("weather"), b.get("glitter"), b.get("air")
    if not w:
        return []
    plain = w["ms_median_without_swell"]
    rows = [
        ("whitecaps (foam)", w["ms_median_with_foam"], w["foam_ratio"], None),
        ("a swell", w["ms_median_with_swell"], w["swell_ratio"], None),
        (
            "whitecaps and a swell",
            w["ms_median_with_foam_and_swell"],
            w["foam_swell_ratio"],
            w["budget_ratio"],
        ),
    ]
    if g:
        rows.append(
            (
                "sparkles and circumsolar rings (against the lobe alone)",
                g["on_ms_median"],
                g["ratio"],
                g["budget_ratio"],
            )
        )
    if a:
        rows.append(
            (
                "aerial perspective and the round Earth (against the seed's flat sea)",
                a["on_ms_median"],
                a["ratio"],
                None,
            )
        )
    out = [
        "## What each feature costs the modern frame",
        "",
        f"Modern at {w['width']}×{w['height']}, {w['frames']} frames a variant in alternating "
        f"blocks of one run; the frame without foam and swell: {plain:.1f} ms.",
        "",
        "| feature | median | ratio | budget |",
        "|---|---:|---:|---:|",
    ]
    for name, ms, ratio, budget in rows:
        cap = f"≤ {budget:.2f} ({'met' if ratio <= budget else 'not met'})" if budget else "—"
        out.append(f"| {name} | {ms:.1f} ms | {ratio:.3f} | {cap} |")
    return [*out, ""]


def performance_page() -> str:
    b = load("bench.json")
    m = b.get("machine", {})
    out = [
        "# Performance",
        "",
        "Generated from `docs/data/bench.json`, written by `seamirror bench --json` "
        f"(refresh: `seamirror bench --json > docs/data/bench.json`) on {_machine(m)}.",
        "",
        "Each frame updates the waves at a new time, draws every pass and reads the pixels "
        "back; the figures are the median and 90th percentile after 5 warm-up frames, every "
        "pipeline timed in the same run. Absolute times move with the machine's load (the "
        "load average above; a loaded machine shares its cores with other work), so compare "
        "pipelines within one run: the last column is the ratio to classic in this run.",
        "",
    ]
    res = b["results"]
    base = next((r["ms_median"] for r in res if r["pipeline"] == "classic"), None)
    out += [
        "| pipeline | size | grid | frames | median | p90 | / classic |",
        "|---|---|---|---:|---:|---:|---:|",
    ]
    for r in res:
        ratio = f"{r['ms_median'] / base:.2f}" if base else "—"
        grid = "×".join(str(g) for g in r.get("grid", [])) or "—"
        out.append(
            f"| {r['pipeline']} | {r['width']}×{r['height']} | {grid} | {r['frames']} | "
            f"{r['ms_median']:.1f} ms | {r['ms_p90']:.1f} ms | {ratio} |"
        )
    out += [
        "",
        "The reference is not a real-time pipeline and `bench` leaves it out: its times "
        "are in the [validation](validation.md) table.",
        "",
    ]
    out += _feature_costs(b)
    if b.get("extras"):
        out += ["## CPU work", "", "| work | median | target |", "|---|---:|---:|"]
        for e in b["extras"]:
            target = f"< {e['target_ms']:g} ms" if e.get("target_ms") else "—"
            n = e.get("runs")
            runs = f" ({n} run{'s' if n != 1 else ''})" if n else ""
            out.append(f"| {_cell(e['name'])}{runs} | {e['ms_median']:.1f} ms | {target} |")
        out.append("")
    if b.get("breakdown"):
        out += [
            "## Where a classic frame goes (`bench --breakdown`)",
            "",
            "| step | median | of which this step |",
            "|---|---:|---:|",
        ]
        for row in b["breakdown"]:
            out.append(
                f"| {_cell(row['step'])} | {row['ms_median']:.1f} ms | "
                + (f"{row['delta_ms']:.1f} ms |" if "delta_ms" in row else "— |")
            )
        out.append("")
    notes = ROOT / "docs" / "notes" / "performance.md"
    if notes.exists():  # the hand-written part: what the figures mean, no figures in it
        out += [notes.read_text()]
    if b.get("animate"):
        out += [
            "## Clips (`bench --animate`)",
            "",
            "```json",
            json.dumps(b["animate"], indent=2),
            "```",
            "",
        ]
    return "\n".join(out)


def layout_page() -> str:
    """reference/layout.md: every module of the package with the first sentence of its
    docstring, read from the source (no import), in package order."""
    import importlib.util

    spec = importlib.util.find_spec("seamirror")
    assert spec is not None and spec.submodule_search_locations
    base = Path(next(iter(spec.submodule_search_locations)))
    out = [
        "# Package layout",
        "",
        "Every module of `src/seamirror/`, with the first sentence of its docstring; "
        "generated from the source when the site is built, so it follows the code as modules "
        "move. Shaders live in `gl/shaders/` (GLSL 3.30, one file per stage or library).",
        "",
        "| module | what it holds |",
        "|---|---|",
    ]
    for modules in package_modules().values():
        for m in modules:
            rel = Path(*m.split(".")[1:])
            path = (base / rel).with_suffix(".py")
            if not path.exists():  # a package (gl/shaders/ is data beside gl/shaders.py)
                path = base / rel / "__init__.py"
            doc = ast.get_docstring(ast.parse(path.read_text())) or ""
            para = " ".join(doc.split("\n\n")[0].split())
            sentence = re.match(r"(.+?\.)(\s|$)", para)
            first = sentence.group(1) if sentence else para
            out.append(f"| `{m}` | {_cell(first)} |")
    return "\n".join(out) + "\n"


def sparkle_page() -> str:
    """The sparkle statistics of docs/data/sparkle.json (scripts/measure_sparkle.py)."""
    d = load("sparkle.json")
    sc = d["scene"]
    rows = [
        "| | median | 90th percentile | 99th percentile | saturated fraction | pixels |",
        "|---|---|---|---|---|---|",
    ]
    for name, st in d["pipelines"].items():
        rows.append(
            f"| {name} | {st['median']:.1f} | {st['p90']:.1f} | {st['p99']:.1f} | "
            f"{st['saturated']:.4f} | {st['pixels']} |"
        )
    r = d["ratio"]
    rows.append(
        "| modern / reference | "
        + " | ".join("-" if r[k] is None else f"{r[k]:.2f}" for k in ("median", "p90", "p99"))
        + " | "
        + ("-" if r["saturated"] is None else f"{r['saturated']:.2f}")
        + " | |"
    )
    sun_rows = [
        "| | mean radiance | 99th pct / mean | 99.9th pct / mean | pixels with no glitter |",
        "|---|---|---|---|---|",
    ]
    for name, st in d["pipelines"].items():
        g = st.get("sun")
        if g:
            sun_rows.append(
                f"| {name} | {g['mean']:.3g} | {g['p99_over_mean']:.1f} | "
                f"{g['p999_over_mean']:.1f} | {g['dark_fraction']:.3f} |"
            )
    rest_rows = [
        "| | median | 90th percentile | mean |",
        "|---|---|---|---|",
    ]
    for name, st in d["pipelines"].items():
        g = st.get("rest")
        if g:
            rest_rows.append(f"| {name} | {g['median']:.3g} | {g['p90']:.3g} | {g['mean']:.3g} |")
    return "\n".join(
        [
            "# Sparkle statistics",
            "",
            "Generated from `docs/data/sparkle.json`, written by "
            "`python scripts/measure_sparkle.py` (refresh: run it and commit the JSON and "
            "`docs/images/sparkle_crop.png`).",
            "",
            f"The scene: the eye {sc['eye_m']:g} m above the sea, the sun "
            f"{sc['sun_elevation_deg']:g} deg up straight ahead, a {sc['fov_deg']:g} deg view "
            "onto its mirror point, "
            f"{sc['size'][0]}x{sc['size'][1]} pixels, {sc['wind']:g} m/s, no foam, times "
            f"{', '.join(f'{t:g}' for t in sc['times'])} s; the reference at "
            f"{sc['reference_spp']} rays a pixel. Facets of {1000 * d['facet_edge_m']:.1f} mm. "
            "The glitter core: the pixels whose facet slope has a Cox-Munk density above "
            "e^-1/2 of its peak. Values: 8-bit luma of the final image.",
            "",
            *rows,
            "",
            "The glitter alone (the sun's term, linear, the same pixels): its mean, and its "
            "upper percentiles over that mean.",
            "",
            *sun_rows,
            "",
            "The rest of the light (the reflected sky and its aureole, the water; linear, the "
            "same pixels): what sets the core's median and 90th percentile, where most pixels "
            "hold no lit facet.",
            "",
            *rest_rows,
            "",
            "![The glitter core, 4x: modern above, the reference below]"
            "(../images/sparkle_crop.png)",
            "",
        ]
    )


def changelog_page() -> str:
    return (ROOT / "CHANGELOG.md").read_text()


def generated_pages() -> dict[str, str]:
    """Every generated page: docs-relative path -> Markdown."""
    pages = {
        "reference/cli.md": cli_reference(),
        "reference/scene.md": scene_reference(),
        "reference/layout.md": layout_page(),
        "changelog.md": changelog_page(),
        **api_pages(),
    }
    for page, name, make in (
        ("validation.md", "quality.json", validation_page),
        ("performance.md", "bench.json", performance_page),
        ("guide/sparkle-stats.md", "sparkle.json", sparkle_page),
    ):
        pages[page] = (
            make()
            if (DATA / name).exists()
            else (
                f"# {page[:-3].title()}\n\nNo `docs/data/{name}` is committed yet: run the "
                "command named in the development page and commit its JSON.\n"
            )
        )
    return pages


def api_nav() -> list:
    """The API section of the nav: the index, then one entry per generated page."""
    pages = api_pages()
    return ["reference/api/index.md"] + [
        {(pages[p].splitlines()[0].lstrip("# ")): p} for p in pages if p != "reference/api/index.md"
    ]


if __name__ == "__main__":  # print one page: python scripts/docs_pages.py reference/cli.md
    import sys

    print(generated_pages()[sys.argv[1]])
