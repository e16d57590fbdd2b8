"""Training, evaluation and ONNX export (torch). May import from `service`, never the reverse."""
