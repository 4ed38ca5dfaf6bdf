"""Everything behind ``ateks bench``: one module per bench, each returning its figures."""
