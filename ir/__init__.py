"""Neutral values shared by analysis and the back ends: imports nothing of the project."""
