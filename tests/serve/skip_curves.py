"""Stands in for tools/plot/curves.py (through UMBRA_PLOT_SCRIPT) in the serve tests that do not look
at the curves: matplotlib over a long run costs seconds, and the curves are tested in tests/plot."""
