"""Drake LeafSystems: thin adapters around the numerical cores, with declared ports."""
