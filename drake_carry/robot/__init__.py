"""TALOS from example-robot-data and the table as Drake bodies; meshes for the replays."""
