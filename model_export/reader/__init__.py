"""The sketch reader: training data, model, training and export (the runtime is service/inference/sketch_reader.py)."""
