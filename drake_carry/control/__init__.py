"""Whole-body inverse-dynamics QP core (no Drake systems code)."""
