"""The RAPT language front end: source text to an AST with spans.

`parse(source, diags) -> Program` never raises on bad input; errors go to
`diags`. `print_program(program)` writes a program back as source text.
"""
from rapt.syntax.ast import Program, dump, strip_positions
from rapt.syntax.parser import parse
from rapt.syntax.printer import print_program

__all__ = ["Program", "dump", "parse", "print_program", "strip_positions"]
