"""Inference on the committed ONNX models (onnxruntime + numpy)."""
