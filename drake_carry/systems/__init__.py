"""Drake LeafSystems: thin adapters with declared ports around the numerical cores."""
