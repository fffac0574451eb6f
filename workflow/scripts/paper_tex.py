"""Helpers of the paper_* scripts: LaTeX text, numbers and macro names.

Not a rule's script itself: the paper_* scripts import it (Snakemake puts this folder on
the path of every script it runs).
"""

from __future__ import annotations

import math
import re

DIGITS = "Zero One Two Three Four Five Six Seven Eight Nine".split()
SPECIAL = {"\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "_": r"\_", "%": r"\%",
           "#": r"\#", "&": r"\&", "$": r"\$", "^": r"\^{}", "~": r"\~{}",
           "|": r"\textbar{}", "<": r"\textless{}", ">": r"\textgreater{}"}
NOT_AVAILABLE = r"\textit{n/a}"


def camel(name: str) -> str:
    """cantilever_test1 -> CantileverTestOne (LaTeX macro names take letters only)."""
    word = "".join(part.capitalize() for part in name.replace("-", "_").split("_"))
    return "".join(DIGITS[int(c)] if c.isdigit() else c for c in word)


def tex(text) -> str:
    """Plain text (a metric's name, a path, a commit) made safe for LaTeX."""
    return "".join(SPECIAL.get(c, c) for c in str(text))


def breakable(text) -> str:
    """tex(text) with line breaks allowed after '/', '_', ',' and a '.' before a letter
    (paths and dotted names in narrow cells; a decimal point stays whole)."""
    out = tex(text)
    for mark in ("/", r"\_", ","):
        out = out.replace(mark, mark + r"\allowbreak{}")
    return re.sub(r"\.(?=[A-Za-z])", r".\\allowbreak{}", out)


def ragged(width: str) -> str:
    """A ragged-right paragraph column of an array/longtable preamble (package array)."""
    return rf">{{\raggedright\arraybackslash}}p{{{width}}}"


def sci(x: float, digits: int = 3) -> str:
    r"""A number for a table in math mode: 0.61, 5\times10^{-5}, 6\times10^{6}."""
    if x is None or not math.isfinite(x):
        return NOT_AVAILABLE
    if x == 0 or 1e-3 <= abs(x) < 1e4:
        return f"${float(f'{x:.{digits}g}'):g}$"
    exponent = math.floor(math.log10(abs(x)))
    mantissa = float(f"{x / 10**exponent:.{digits}g}")
    if mantissa == 1.0:
        return f"$10^{{{exponent}}}$"
    return f"${mantissa:g}\\times10^{{{exponent}}}$"


def fixed(x: float, fmt: str) -> str:
    """``format(x, fmt)``, or n/a for a missing or non-finite value."""
    if x is None or not math.isfinite(x):
        return NOT_AVAILABLE
    text = format(x, fmt)
    return rf"\ensuremath{{{text}}}" if text[0] in "+-" else text


def spoken_list(items: list[str]) -> str:
    """'a', 'a and b', 'a, b and c'."""
    items = list(items)
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def macro_lines(macros: dict[str, str], script: str) -> list[str]:
    """\\newcommand lines of a generated file, sorted by name, with its do-not-edit line."""
    lines = [f"% Written by the workflow (workflow/scripts/{script}): do not edit."]
    lines += [rf"\newcommand{{\{name}}}{{{value}}}" for name, value in sorted(macros.items())]
    return lines


def tabular(columns: str, header: list[str], rows: list[list[str]],
            sections: dict[int, str] | None = None) -> list[str]:
    """A booktabs tabular: header, rows, and a \\midrule + spanning label before row k for
    each k of ``sections``."""
    sections = sections or {}
    width = len(header)
    lines = [rf"\begin{{tabular}}{{{columns}}}", r"\toprule", " & ".join(header) + r" \\"]
    for k, row in enumerate(rows):
        if k in sections:
            lines += [r"\midrule", rf"\multicolumn{{{width}}}{{l}}{{\emph{{{sections[k]}}}}} \\"]
        elif k == 0:
            lines.append(r"\midrule")
        lines.append(" & ".join(row) + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}"]
    return lines


def longtable(script: str, columns: str, caption: str, header: str,
              rows: list[list[str]]) -> list[str]:
    """A small-print booktabs longtable of a generated file, with its do-not-edit line:
    ``caption`` (label included), the ``header`` line repeated on every page, the rows."""
    lines = [f"% Written by the workflow (workflow/scripts/{script}): do not edit.",
             r"\begingroup\footnotesize\setlength{\tabcolsep}{3pt}",
             r"\begin{longtable}{" + columns + "}",
             caption + r"\\",
             r"\toprule", header, r"\midrule", r"\endfirsthead",
             r"\toprule", header, r"\midrule", r"\endhead",
             r"\bottomrule", r"\endlastfoot"]
    lines += [" & ".join(row) + r" \\" for row in rows]
    lines += [r"\end{longtable}", r"\endgroup"]
    return lines
