"""Diagnostics: spans, codes, the per-run collector and the renderer.

The library never prints; every stage reports into one `Diagnostics` collector,
and the CLI renders it.
"""
from rapt.diagnostics.codes import Code
from rapt.diagnostics.core import Diagnostic, Diagnostics, Severity, Span
from rapt.diagnostics.render import render, render_all

__all__ = ["Code", "Diagnostic", "Diagnostics", "Severity", "Span", "render", "render_all"]
