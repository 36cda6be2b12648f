"""Subcommands of ``tribosim``: one module each, exposing ``configure(parser)`` and
``run(args) -> int``. Heavy imports stay inside ``run`` so ``tribosim --help`` is fast."""
