"""The rdsl language aspects, one module per concern."""
