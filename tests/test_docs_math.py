"""The docs site's math: LaTeX between ``$`` (inline) and ``$$`` (displayed) becomes MathML when the site is
built (tools/mkdocs_hooks.py), so the pages read offline without a script."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

import mkdocs_hooks

DOCS = Path(__file__).resolve().parents[1] / "docs"
needs_latex2mathml = pytest.mark.skipif(
    importlib.util.find_spec("latex2mathml") is None, reason="latex2mathml not installed: pip install '.[docs]'"
)


@needs_latex2mathml
def test_inline_and_displayed_math_become_mathml():
    page = (
        '<p>x <span class="arithmatex">\\(a &lt; b^2\\)</span> y</p>'
        '<div class="arithmatex">\\[\n\\omega_e = \\omega - \\frac{\\omega^2 U \\cos\\beta}{g}\n\\]</div>'
    )
    out = mkdocs_hooks.math_to_mathml(page)
    assert "arithmatex" not in out and out.count("<math") == 2
    assert 'display="inline"' in out and 'display="block"' in out
    assert "<mo>&#x0003C;</mo>" in out  # the escaped < is read as the operator, not as markup
    assert "<mfrac>" in out and "<mi>&#x003C9;</mi>" in out  # the fraction and omega


@needs_latex2mathml
def test_text_without_math_is_left_as_it_is():
    page = "<p>costs $5 and <code>$HOME</code></p>"
    assert mkdocs_hooks.math_to_mathml(page) == page


@needs_latex2mathml
def test_every_displayed_formula_of_the_docs_converts():
    formulas = []
    for path in sorted(DOCS.rglob("*.md")):
        formulas += [(path.name, f) for f in re.findall(r"\$\$(.+?)\$\$", path.read_text(encoding="utf-8"), re.S)]
    assert len(formulas) >= 3  # the sea model's and the ship-data page's at least
    for name, latex in formulas:
        page = f'<div class="arithmatex">\\[{latex}\\]</div>'
        assert "<math" in mkdocs_hooks.math_to_mathml(page), name


@needs_latex2mathml
def test_a_formula_whose_mathml_keeps_a_bare_ampersand_is_refused():
    """latex2mathml copies the ``&`` of an environment it does not know (``aligned``) into the MathML as text: the
    page would not be well-formed, so the build stops naming the formula; ``align*`` converts."""
    aligned = '<div class="arithmatex">\\[\\begin{aligned} a &amp;= b \\\\ c &amp;= d \\end{aligned}\\]</div>'
    with pytest.raises(ValueError, match=r"aligned.*a bare '&'"):
        mkdocs_hooks.math_to_mathml(aligned)
    out = mkdocs_hooks.math_to_mathml(aligned.replace("{aligned}", "{align*}"))
    assert "<mtable" in out and not re.search(r"&(?!#?\w+;)", out)


def _page_html(page: str) -> str:
    """A docs page through the site's own markdown extensions (mkdocs.yml) and the hook's math conversion."""
    import markdown
    import yaml

    config = yaml.safe_load((DOCS.parent / "mkdocs.yml").read_text(encoding="utf-8"))
    names, configs = [], {}
    for ext in config["markdown_extensions"]:
        name, options = next(iter(ext.items())) if isinstance(ext, dict) else (ext, None)
        names.append(name)
        configs[name] = dict(options or {})
    configs["pymdownx.snippets"]["base_path"] = [str(DOCS.parent)]
    text = (DOCS / page).read_text(encoding="utf-8")
    return mkdocs_hooks.math_to_mathml(markdown.markdown(text, extensions=names, extension_configs=configs))


#: the modelling pages and the least number of formulas each renders (a little below what they have)
MATH_PAGES = {
    "assumptions.md": 200,
    "criteria.md": 30,
    "guides/tire-models.md": 70,
    "fatigue.md": 40,
    "paper-comparison.md": 25,
    "validation.md": 20,
    "step-study.md": 5,
    "sea.md": 180,
    "operability.md": 10,
    "ship-data.md": 25,
}


@needs_latex2mathml
@pytest.mark.parametrize(("page", "least"), MATH_PAGES.items())
def test_the_modelling_pages_render_their_formulas_as_mathml(page, least):
    """Each page's formulas become MathML, and no ``$`` is left in its text: a formula broken by a table's
    ``|`` or an unpaired ``$`` would show as raw LaTeX."""
    out = _page_html(page)
    assert out.count("<math") >= least, f"{page}: {out.count('<math')} formulas"
    assert "arithmatex" not in out
    text = re.sub(r"<math.*?</math>|<code>.*?</code>|<pre.*?</pre>", "", out, flags=re.S)
    left = [text[max(0, m.start() - 40) : m.end() + 40] for m in re.finditer(r"\$", text)]
    assert not left, f"{page}: raw $ in {left}"


#: how a formula was written before it was math: a Greek letter's name, a function call, a subscript
#: (``mu_y``, ``F_n``), a normal force ``Fn``, a power (``R^2``, not a unit's ``m^2``) or an ASCII comparison
PLAIN_FORMULA = re.compile(
    r"\b(?:mu|lambda|theta|sigma|delta|omega|tau|alpha|rho|phi|pi|kappa|gamma|zeta|Omega)(?:_\w+)?\b"
    r"|\b(?:sqrt|exp|atan2?|cos|sin|tan|max|min|sum|det|int)\("
    r"|\b[A-Za-z]{1,3}_[A-Za-z0-9]{1,4}\b|\bF[nq]\b|<=|>="
    r"|\b(?!(?:m|s|mm|kg)\^)[A-Za-z]+\^-?\d"
)
#: the same in a code span, where a subscript-like name (``tow_bar``) and a comparison are an identifier's or a
#: command's: a Greek letter's name, a function of a formula, a normal force or a power
CODE_FORMULA = re.compile(
    r"\b(?:mu|lambda|theta|sigma|delta|omega|tau|alpha|rho|phi|pi|kappa|gamma|zeta|Omega)(?:_\w+)?\b"
    r"|\b(?:sqrt|exp|atan2?|cos|sin|tan)\(|\bF[nq]\b|\b(?!(?:m|s|mm|kg)\^)[A-Za-z]+\^-?\d"
)
#: the pages whose prose and tables hold no formula outside math (validation.md's tables are the analytic
#: rows' own plain-text notes)
PLAIN_FREE_PAGES = (
    "assumptions.md",
    "criteria.md",
    "guides/tire-models.md",
    "fatigue.md",
    "step-study.md",
    "paper-comparison.md",
    "sea.md",
    "operability.md",
    "ship-data.md",
)
#: a code span that is a key (``gamma``) or a call with plain arguments (``jonswap(omega, hs, tp, gamma=3.3)``)
IDENTIFIER = re.compile(r"[\w.*<>-]+|[\w.]+\((?:\s*[\w.]+(?:=[\w.]+)?\s*,?)*\)")


def _outside_math_and_code(text: str) -> str:
    keep_lines = lambda m: "\n" * m.group(0).count("\n")  # noqa: E731 - line numbers stay those of the page
    for pattern, flags in (
        (r"^```.*?^```", re.S | re.M),
        (r"\$\$.+?\$\$", re.S),
        (r"`[^`]*`", 0),
        (r"(?<!\\)\$(?!\s)(?:\\.|[^\\$])+?(?<!\s)\$", 0),
    ):
        text = re.sub(pattern, keep_lines, text, flags=flags)
    return text


@pytest.mark.parametrize("page", PLAIN_FREE_PAGES)
def test_no_plain_text_formula_is_left_outside_math_or_code(page):
    text = _outside_math_and_code((DOCS / page).read_text(encoding="utf-8"))
    found = [
        f"line {n}: {m.group(0)!r} in {line.strip()[:100]!r}"
        for n, line in enumerate(text.splitlines(), start=1)
        for m in PLAIN_FORMULA.finditer(line)
    ]
    assert not found, f"{page}: " + "; ".join(found[:10])


@pytest.mark.parametrize("page", PLAIN_FREE_PAGES)
def test_no_formula_is_written_as_code(page):
    """Code spans are identifiers and commands (scenario keys, outputs, `--set` items), not formulas."""
    spans = re.findall(r"`([^`\n]+)`", (DOCS / page).read_text(encoding="utf-8"))
    formulas = [s for s in spans if CODE_FORMULA.search(s) and not IDENTIFIER.fullmatch(s)]
    assert not formulas, f"{page}: {formulas[:10]}"


def test_the_plain_formula_patterns_find_what_they_are_for():
    """The scan is not blind: the plain-text forms the pages had are found, units, math and code are not."""
    plains = ("Ly_max = mu_y Fn / k_y", "x / sqrt(x^2 + v0^2)", "0.6 m R^2", "|lambda| dt <= 2.5", "F2 exp(mu alpha)")
    for plain in plains:
        assert PLAIN_FORMULA.search(_outside_math_and_code(plain)), plain
        assert CODE_FORMULA.search(plain), plain
    for fine in ("7.0 kg m^2 and 0.5 m/s^2", r"$\mu_y F_n / k_y$", "`tire_force`", "tire_1 [s]"):
        assert not PLAIN_FORMULA.search(_outside_math_and_code(fine)), fine
    for code in ("tow_bar.<name>.axial", "winches.*.rope.breaking_load", "0 <= speed < max_line_speed / 2"):
        assert not CODE_FORMULA.search(code), code
    for call in ("cos2s(theta, s)", "jonswap(omega, hs, tp, gamma=3.3)", "gamma"):
        assert IDENTIFIER.fullmatch(call), call
    for formula in ("k = omega^2 / g", "tan(phi) = d / (u_y h)", "sqrt(2) mu Fn"):
        assert CODE_FORMULA.search(formula) and not IDENTIFIER.fullmatch(formula), formula
