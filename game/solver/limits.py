"""The largest problems the solver takes from outside: the command line and the level format.

Beyond these the answers stay correct but the work does not stay small: a
rope of N arcs costs about N**3 per step (see game/solver/README.md,
"Performance"), and nothing the game draws needs more than a few dozen arcs.
"""

#: most arcs of a curve, a rod or a rope, wherever N is read from a file or a command line
MAX_ARCS = 64
