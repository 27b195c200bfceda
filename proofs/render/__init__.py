"""Rendering results for people and tools: the terminal table, JUnit, progress, SVG figures, atomic files."""
