"""The scenarios (stand, walk, follow, carry, the predictor assessment): their settings, their
Diagrams, the runner and the run metrics."""
