"""Clear errors for a bad raw log (DESIGN.md §10): each names the log's file and the field or row."""

from __future__ import annotations


class RawLogError(ValueError):
    """A raw log is unusable; the message names the file and the field, row or camera."""


class RawLogMissingError(RawLogError, FileNotFoundError):
    """A folder or file of a raw log is missing (also a FileNotFoundError)."""
