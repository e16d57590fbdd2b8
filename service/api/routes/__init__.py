"""The routes, one module per group: health, patterns (validate, encode, decode), generate, models, demo."""
