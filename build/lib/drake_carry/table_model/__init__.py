"""The table's optimal-control model: dynamics, cost weights, generation and prediction."""
