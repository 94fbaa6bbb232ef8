"""Reading the small text files a user names (tickets, configs)."""

from __future__ import annotations

from collections.abc import Callable


def read_text(path: str, error: Callable[[str, str], Exception]) -> str:
    """The file's text (UTF-8); error(path, "cannot read: <reason>") raised
    when it cannot be opened, read or decoded."""
    try:
        with open(path, encoding="utf-8") as file:
            return file.read()
    except (OSError, UnicodeDecodeError) as failure:
        reason = failure.strerror if isinstance(failure, OSError) and failure.strerror else str(failure)
        raise error(path, f"cannot read: {reason}") from failure
