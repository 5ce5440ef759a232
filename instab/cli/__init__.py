"""Command-line interface (``instab``): thin wrappers over the public API, one module per subcommand."""
