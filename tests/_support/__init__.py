"""Shared test support: model builders (``systems``), independent reference solutions (``references``),
signal measurements (``signals``) and the MoorDyn cross-check cases (``moordyn_cases``).

Importable as ``_support`` because pyproject's pytest settings put ``tests/`` on the path.
"""
