"""The HTTP application: `uvicorn service.app:app`.

Routes stay thin; the pattern format lives in `service.pattern`. This first version serves health and
pattern validation; the model endpoints (/encode, /decode, /generate) arrive with the trained models.
"""

from __future__ import annotations

from typing import Any

from fastapi import Body, FastAPI
from fastapi.responses import JSONResponse
from pydantic import BaseModel

from .pattern.validation import validate_document

app = FastAPI(
    title="SewingLDM-serve",
    version="0.1.0",
    description="Sewing patterns (GarmentCode specification JSON) from text, sketches and body measurements.",
)


class Health(BaseModel):
    status: str


class ProblemOut(BaseModel):
    where: str
    what: str


class ValidationReport(BaseModel):
    valid: bool
    problems: list[ProblemOut]


@app.get("/livez", response_model=Health, tags=["health"])
def livez() -> Health:
    """The process is up."""
    return Health(status="ok")


@app.get("/readyz", response_model=Health, tags=["health"], responses={503: {"model": Health}})
def readyz():
    """Ready to serve generation: not until trained models are installed under service/models/."""
    return JSONResponse(status_code=503, content={"status": "no models installed"})


@app.post("/validate", response_model=ValidationReport, tags=["patterns"])
def validate(specification: dict[str, Any] = Body(..., description="A GarmentCode *_specification.json document")) -> ValidationReport:
    """Check a pattern: every problem with where it is and what is wrong."""
    _, problems = validate_document(specification)
    return ValidationReport(valid=not problems, problems=[ProblemOut(where=p.where, what=p.what) for p in problems])
