"""Recorded pedestrians: readers of the ETH/UCY files and the shipped sample."""
