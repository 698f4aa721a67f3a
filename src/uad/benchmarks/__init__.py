"""Benchmarks that print Markdown tables (timings are measured here, never asserted in tests)."""
