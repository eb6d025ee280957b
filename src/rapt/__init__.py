"""RAPT: a language and compiler for robot assembly tasks at the object level.

`rapt.pipeline` runs the stages (`check_source`, `solve_source`, `solve_model`);
`rapt.cli` is the command line. See README.md and docs/architecture.md.
"""
