"""Root pytest configuration: what the doctest collection must not import."""
collect_ignore_glob = [
    "src/*/setup.py",
    "src/*/launch/*",
    "build/*",
    ".venv/*",
]
