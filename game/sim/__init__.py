"""The simulation layer: levels, the world (pymunk bodies and super-circle ropes), rules, replays.

Imports pymunk and :mod:`game.solver`, never pygame.
"""
