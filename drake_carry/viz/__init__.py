"""Figures (matplotlib) and Meshcat HTML replays."""
