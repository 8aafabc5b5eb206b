"""MkDocs hooks of the docs site (``mkdocs.yml``): the generated references are written before each build.

``on_pre_build`` runs ``tools/docs_reference.py`` into the site's ``docs/reference/`` (a file is rewritten
only when its text changes, so ``mkdocs serve`` does not rebuild in a loop). ``on_page_markdown`` puts the
checkout's ``CONTRIBUTING.md`` and ``tools/README.md`` into the contributing page where it says
``{{ include FILE }}`` (their headings one level down, their links to each other turned into links
within the page), so that the site and the checkout read one text, and the table of the benchmark
scripts (each with its docstring's first paragraph) where it says ``{{ benchmarks }}``. ``on_page_content``
turns the pages' math (``$...$`` inline, ``$$...$$`` displayed, marked by ``pymdownx.arithmatex``) into
MathML with ``latex2mathml``: the browser draws it, no script and no network needed to read the site.
"""

from __future__ import annotations

import ast
import html
import re
from pathlib import Path

import docs_reference  # a sibling: MkDocs puts a hook's folder on sys.path while it loads the hook

ROOT = Path(__file__).resolve().parent.parent
#: links of the files included from the checkout, to the sections of docs/contributing.md
ROOT_LINKS = {"](tools/README.md)": "](#developer-tools-tools)"}
_INCLUDE = re.compile(r"^\{\{ include ([\w./-]+) \}\}$", re.M)
_BENCHMARKS = "{{ benchmarks }}"
#: the math pymdownx.arithmatex (generic mode) leaves in a page's HTML, inline and displayed
_MATH = re.compile(
    r'<span class="arithmatex">\\\((?P<inline>.*?)\\\)</span>|<div class="arithmatex">\\\[(?P<block>.*?)\\\]</div>',
    re.S,
)


#: an ``&`` that does not start a character reference: latex2mathml copies the column separators of an
#: environment it does not know into the MathML as text, which is not well-formed markup
_RAW_AMPERSAND = re.compile(r"&(?!#?\w+;)")


def on_pre_build(config, **kwargs) -> None:
    docs_reference.write(Path(config["docs_dir"]))


def on_page_markdown(markdown: str, page, config, files, **kwargs) -> str:
    if page.file.src_uri != "contributing.md":
        return markdown
    markdown = markdown.replace(_BENCHMARKS, benchmarks_table(ROOT / "benchmarks"))
    return _INCLUDE.sub(lambda m: _included(ROOT / m.group(1)), markdown)


def on_page_content(html_text: str, page, config, files, **kwargs) -> str:
    return math_to_mathml(html_text)


def math_to_mathml(html_text: str) -> str:
    """A page's HTML with each arithmatex span or block replaced by its MathML (a LaTeX error, or MathML that
    would keep a bare ``&``, raises, naming the formula)."""
    from latex2mathml.converter import convert

    def mathml(m: re.Match) -> str:
        block = m.group("block") is not None
        latex = html.unescape(m.group("block") if block else m.group("inline")).strip()
        try:
            out = convert(latex, display="block" if block else "inline")
        except Exception as err:  # latex2mathml raises its own exception classes
            raise ValueError(f"the formula {latex!r} is not LaTeX that latex2mathml reads: {err}") from err
        if _RAW_AMPERSAND.search(out):  # an environment latex2mathml does not know (e.g. aligned) keeps its &
            raise ValueError(
                f"the formula {latex!r} is not LaTeX that latex2mathml reads: a bare '&' in its MathML "
                "(use align* or cases for aligned rows)"
            )
        return out

    return _MATH.sub(mathml, html_text)


def benchmarks_table(folder: Path) -> str:
    """A table of the benchmark scripts in ``folder``, each with the first paragraph of its docstring."""
    rows = ["| script | what it measures |", "|---|---|"]
    for path in sorted(folder.glob("*.py")):
        doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8"))) or ""
        first = " ".join(doc.split("\n\n")[0].split()).replace("|", "\\|")
        rows.append(f"| `benchmarks/{path.name}` | {first} |")
    return "\n".join(rows)


def _included(path: Path) -> str:
    """A file of the checkout, its headings one level down (its title dropped), its links rewritten."""
    lines, fenced = [], False
    for line in path.read_text(encoding="utf-8").splitlines():
        fenced ^= line.startswith("```")
        if not fenced and line.startswith("# "):
            continue
        lines.append("#" + line if not fenced and line.startswith("#") else line)
    text = "\n".join(lines)
    for old, new in ROOT_LINKS.items():
        text = text.replace(old, new)
    return text
