"""The simulator: world state, components, kernels and the setting."""
