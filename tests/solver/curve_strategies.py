"""Hypothesis strategies of arc curves, shared by the curve tests."""

from hypothesis import strategies as st

from game.solver.curve import ArcCurve


@st.composite
def arc_curves(draw, most: int = 5):
    """1 to ``most`` random curves of 1 to 9 arcs (curvatures within 0.2 1/px, lengths 0.5 to 120 px)."""
    count = draw(st.integers(1, most))
    curves = []
    for _ in range(count):
        n = draw(st.integers(1, 9))
        curvatures = draw(st.lists(st.floats(-0.2, 0.2), min_size=n, max_size=n))
        lengths = draw(st.lists(st.floats(0.5, 120.0), min_size=n, max_size=n))
        origin = draw(st.tuples(st.floats(-500, 500), st.floats(-500, 500)))
        curves.append(ArcCurve(origin, draw(st.floats(-7.0, 7.0)), curvatures, lengths))
    return curves
