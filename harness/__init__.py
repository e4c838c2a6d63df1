"""The harv harness: JSBSim adapter, fixed-rate loop, scenarios, run logs, batches, plots, CLI."""
