"""The pattern auto-encoder: edge tokens -> bounded FSQ latent -> edge tokens."""
