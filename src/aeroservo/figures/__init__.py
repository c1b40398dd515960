"""Figures: the one style, the paper's plots, the aircraft schematic and the search's plots."""
