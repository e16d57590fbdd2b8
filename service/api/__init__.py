"""The HTTP layer: request and response models, dependencies, error handlers, routes. `service.app` assembles it."""
