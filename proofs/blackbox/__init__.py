"""Black-box Python controllers: falsification in the reference simulator, property-based tests
against the command-level catalogue, and a symbolic mode for pure-arithmetic functions."""
