"""Robot YAML (TALOS adaptation and controller settings), installed as drake_carry.models."""
