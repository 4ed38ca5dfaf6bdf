"""Mutation testing as a development tool (not run in CI): ``python -m tests.mutation``.

Mutants are made with cosmic-ray's operators, restricted to the plausible bugs of ``OPERATORS``;
each runs against the tests that cover its module, in a private copy of the checkout. See
docs/testing.md.
"""
