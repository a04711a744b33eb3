"""Case files: TOML with units on every quantity, validated by pydantic, converted to the model."""

from tocabs.case.errors import CaseError, Problem
from tocabs.case.load import load_case, load_case_data, load_case_text, load_controllers, read_tables
from tocabs.case.schema import CaseModel
from tocabs.case.units import to_si


def case_schema() -> dict:
    """The JSON schema of a case file."""
    return CaseModel.model_json_schema()


__all__ = [
    "CaseError",
    "CaseModel",
    "Problem",
    "case_schema",
    "load_case",
    "load_case_data",
    "load_case_text",
    "load_controllers",
    "read_tables",
    "to_si",
]
