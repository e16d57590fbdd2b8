"""The conditions a pattern is generated from: text prompts, garment sketches, body measurements."""
