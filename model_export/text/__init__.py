"""The text encoder: all-MiniLM-L6-v2 token features, exported to ONNX for the runtime."""
