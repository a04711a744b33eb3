"""Result datasets and their files: :func:`open_result` reads every file tocabs writes."""

from tocabs.results.ncfile import ResultReadError, open_result

__all__ = ["ResultReadError", "open_result"]
