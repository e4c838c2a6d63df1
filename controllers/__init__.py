"""Flight controllers for the HARV: nonlinear dynamic inversion with control allocation."""
