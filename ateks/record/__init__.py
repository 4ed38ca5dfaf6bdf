"""Recording, figures and metrics of runs."""
