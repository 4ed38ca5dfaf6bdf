"""The files users write and the files ATEKS ships: YAML that remembers where each value came
from (``yamlsource``), located problems (``diagnostics``), telling a file's kind and checking it
(``inputs``), JSON Schemas for editors (``schemas``) and the built-in data (``resources``)."""
