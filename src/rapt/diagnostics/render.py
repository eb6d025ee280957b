"""Text rendering: `FILE:LINE:COL: error: MESSAGE [CODE]`, the line, a caret."""
from __future__ import annotations

from rapt.diagnostics.core import Diagnostic, Diagnostics


def _source_line(source: str, line: int) -> str | None:
    lines = source.splitlines()
    if 1 <= line <= len(lines):
        return lines[line - 1].expandtabs(1)
    return None


def render(diag: Diagnostic, source: str, filename: str) -> str:
    if diag.span is None:
        head = f"{filename}: {diag.severity.value}: {diag.message} [{diag.code.value}]"
        out = [head]
    else:
        sp = diag.span
        out = [f"{filename}:{sp.line}:{sp.column}: {diag.severity.value}: {diag.message} [{diag.code.value}]"]
        text = _source_line(source, sp.line)
        if text is not None:
            width = 1
            if sp.end_line == sp.line and sp.end_column > sp.column:
                width = min(sp.end_column - sp.column, max(len(text) - sp.column + 1, 1))
            out.append("    " + text)
            out.append("    " + " " * (sp.column - 1) + "^" + "~" * (width - 1))
    for message, span in diag.notes:
        where = f"{filename}:{span.line}:{span.column}: " if span else f"{filename}: "
        out.append(f"{where}note: {message}")
        if span is not None:
            text = _source_line(source, span.line)
            if text is not None:
                out.append("    " + text)
    return "\n".join(out)


def render_all(diags: Diagnostics) -> str:
    return "\n".join(render(d, diags.source, diags.filename) for d in diags.sorted())
