"""docs/case-file.md documents every key of the case-file models, each in its table's section."""

from __future__ import annotations

import typing
from pathlib import Path

import pytest
from pydantic import BaseModel, TypeAdapter

from tocabs.case import load_case_text, read_tables
from tocabs.case.schema import (
    AnchorCase,
    CableCase,
    CableTypeCase,
    CaseModel,
    ControllerCase,
    DepthControllerCase,
    DepthPitchControllerCase,
    EnvironmentCase,
    HarmonicCase,
    NoiseCase,
    PayoutCase,
    PitchControllerCase,
    PointBodyCase,
    RigidBodyCase,
    SeabedCase,
    SectionCase,
    ShipCase,
    SimulationCase,
    SurfaceCase,
    SweepCase,
    WavesCase,
)

DOC = (Path(__file__).parents[2] / "docs" / "case-file.md").read_text()
HEADINGS = {
    CaseModel: "## Top level",
    SimulationCase: "## `[simulation]`",
    EnvironmentCase: "## `[environment]`",
    SeabedCase: "### `[environment.seabed]`",
    AnchorCase: "## `[anchors.NAME]`",
    ShipCase: "## `[ship]`",
    HarmonicCase: "### `[[ship.tow_point_motion]]`",
    CableTypeCase: "## `[cable_types.NAME]`",
    CableCase: "## `[[cables]]`",
    SectionCase: "### `sections`",
    PointBodyCase: '### Point bodies (`kind = "point"`)',
    RigidBodyCase: '### Rigid bodies (`kind = "rigid"`)',
    SurfaceCase: "### `[[bodies.NAME.surfaces]]`",
    PayoutCase: "## `[payout]`",
    DepthControllerCase: "## `[[controllers]]`",
    PitchControllerCase: "## `[[controllers]]`",
    DepthPitchControllerCase: "## `[[controllers]]`",
    NoiseCase: "### `noise`",
    SweepCase: "## `[sweep]`",
    WavesCase: "## `[waves]`",
}


def _models(model: type[BaseModel]) -> set[type[BaseModel]]:
    found = {model}
    for field in model.model_fields.values():
        stack = [field.annotation]
        while stack:
            t = stack.pop()
            if isinstance(t, type) and issubclass(t, BaseModel):
                found |= _models(t)
            stack.extend(typing.get_args(t))
    return found


def _section(heading: str) -> str:
    start = DOC.index(heading + "\n")
    rest = DOC[start + len(heading) :]
    ends = [i for i in (rest.find("\n## "), rest.find("\n### ")) if i >= 0]
    return rest[: min(ends, default=len(rest))]


def test_every_model_has_a_section() -> None:
    assert _models(CaseModel) == set(HEADINGS)


@pytest.mark.parametrize("model", list(HEADINGS), ids=[m.__name__ for m in HEADINGS])
def test_every_key_is_documented_in_its_section(model: type[BaseModel]) -> None:
    section = _section(HEADINGS[model])
    for name, field in model.model_fields.items():
        assert f"| `{field.alias or name}` |" in section, f"{field.alias or name} of {model.__name__}"


def _toml_block(heading: str) -> str:
    return _section(heading).split("```toml\n")[1].split("```")[0]


def test_the_documented_example_loads() -> None:
    assert load_case_text(_toml_block("## Example")).cable("main").n_links == 50


def test_the_documented_controller_is_valid() -> None:
    (table,) = read_tables(_toml_block("## `[[controllers]]`"))["controllers"]
    pilot = TypeAdapter(ControllerCase).validate_python(table)
    assert isinstance(pilot, DepthControllerCase) and pilot.setpoint[-1] == (90.0, 100.0)
    assert pilot.noise.depth == 0.02 and pilot.limit == pytest.approx(0.2443461)
