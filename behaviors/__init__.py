"""Built-in ATEKS behavior plugins, registered only through the ``ateks.behaviors`` entry points."""
