"""``ateks sweep``: many seeded runs of scenarios, on a warm local process pool, into one table."""
