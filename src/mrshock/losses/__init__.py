"""Loss coefficients of the MR valve without CFD: the handbook estimate
(:mod:`mrshock.losses.handbook`) and exact laminar solutions in a concentric annulus
(:mod:`mrshock.losses.analytic`), which the CFD checks use too.

A model-layer package beside :mod:`mrshock.hydraulics`: it calls the valve model (the rebound
flow split) and nothing above it. ``fluids`` is imported when an estimate is first made.
"""
