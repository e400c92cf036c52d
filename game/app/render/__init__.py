"""Drawing: ropes, strokes, level pieces, text. Reads state, never changes it."""
