"""The OpenAPI document: FastAPI's, plus the schemas of request bodies a route reads itself (/generate's two formats)."""

from __future__ import annotations

from fastapi import FastAPI
from pydantic import BaseModel


def include_body_schemas(app: FastAPI, models: list[type[BaseModel]]) -> None:
    """Add `models` (and the models they use) to the document's components, where `openapi_extra` refers to them."""
    generate = app.openapi  # FastAPI's own, which caches its result in app.openapi_schema

    def openapi() -> dict:
        if app.openapi_schema is None:
            schema = generate()
            components = schema.setdefault("components", {}).setdefault("schemas", {})
            for model in models:
                model_schema = model.model_json_schema(ref_template="#/components/schemas/{model}")
                for name, definition in model_schema.pop("$defs", {}).items():
                    components.setdefault(name, definition)
                components[model.__name__] = model_schema
            app.openapi_schema = dict(schema, components=dict(schema["components"], schemas=dict(sorted(components.items()))))
        return app.openapi_schema

    app.openapi = openapi
