"""SewingLDM-serve runtime: the pattern format and inference (numpy + onnxruntime, never torch)."""
