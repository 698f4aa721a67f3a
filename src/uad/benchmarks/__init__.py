"""Benchmarks: scripts that print Markdown tables (never asserted in tests)."""
