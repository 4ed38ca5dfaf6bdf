"""The planted bugs of ``python -m tests.mutation --planted`` still apply to the code as it is: a
refactor that moves an anchor must move the plant with it, or the check would plant nothing."""

import pytest

from ateks.files.resources import REPO_ROOT
from tests.mutation.planted import PLANTS, planted_source


@pytest.mark.parametrize("plant", PLANTS, ids=lambda plant: plant.name)
def test_each_plant_changes_its_file_once_and_names_tests_that_exist(plant):
    text = (REPO_ROOT / plant.path).read_text()
    planted = planted_source(plant, text)
    assert planted != text and planted.count(plant.new) == text.count(plant.new) + 1
    compile(planted, plant.path, "exec")  # the bug is code that runs, not a syntax error
    for test in plant.tests:
        file, _, name = test.partition("::")
        assert (REPO_ROOT / file).exists(), test
        assert not name or f"def {name}(" in (REPO_ROOT / file).read_text(), test
