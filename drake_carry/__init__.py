"""drake_carry: a pro-active humanoid partner for carrying a table, on Drake."""

__version__ = "0.1.0"
