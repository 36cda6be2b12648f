"""Subcommands of ``tribosim``: one module each, exposing ``configure(parser)`` and
``run(args) -> int``.

``tribosim --help`` imports every command module to build its parser, so a command
module imports at its top only the standard library and modules that ``tribosim``
itself loads (``tribo_common.units``, ``tribo_common.kernel_start``, the option
groups); the configuration models (pydantic), numpy, numba, the sweep, the bag tools
and ROS are imported by the functions that run the command
(``tests/workspace/test_imports.py`` checks what ``--help`` loads)."""
