"""Offline optimiser for the Herbst manoeuvre: point-mass model, steepest descent, collocation."""
