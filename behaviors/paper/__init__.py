"""The paper's method as written (profile ``paper``): one control law, eq. 3-5 and the ratio law.

Each class here stands in for the default behavior named by its ``variant_of`` when a run, a
scenario or a leg says ``profile: paper``. docs/perception.md lists every sentence of the paper
these classes follow and the reading taken where it is silent.
"""
