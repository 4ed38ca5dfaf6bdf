"""The CLI behaves like the tools a robotics user runs daily: `--version`, `-h` everywhere."""

from importlib.metadata import version

import pytest
from typer.testing import CliRunner

from ateks.cli import app


def test_version_prints_the_installed_version():
    done = CliRunner().invoke(app, ["--version"])
    assert done.exit_code == 0 and done.output == f"ateks {version('ateks')}\n"


@pytest.mark.parametrize("command", [[], ["run"], ["import", "rosmap"], ["bench", "nav"]])
def test_h_is_help_for_every_command(command):
    short, long = (CliRunner().invoke(app, [*command, flag]) for flag in ("-h", "--help"))
    assert short.exit_code == long.exit_code == 0
    assert short.output == long.output and "Usage: " in short.output
