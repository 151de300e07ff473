"""Pictures of simulated runs: the world frame, time series and animations.

`pugu.plots.world` reconstructs a run in a world frame from the egocentric
states and the recorded controls (no matplotlib there); `figure` draws the
trajectory picture (the paper's Figure 1), `series` the veracities, controls
and utility over time, `animate` a GIF of the run, `labels` keeps labels
off each other, and `save` writes files safely. Figures are built on
matplotlib's object API with the Agg canvas, so drawing never needs a
display and never touches pyplot's global state.
"""
