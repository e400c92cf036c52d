"""Scenes of the game and the stack that runs them (:mod:`.base`)."""
