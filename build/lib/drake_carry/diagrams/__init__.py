"""Scenario YAML (the defaults of every scenario command), installed as drake_carry.diagrams."""
