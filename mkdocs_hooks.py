"""mkdocs hook: the CLI reference page, generated from the commands themselves (typer's own
Markdown for a click command tree), so it cannot drift from `ateks --help`."""

from __future__ import annotations

import typer
import typer.cli

from ateks.cli import app


def cli_reference() -> str:
    """The Markdown of every `ateks` command, its arguments and its options."""
    command = typer.main.get_command(app)
    context = typer.Context(command)
    return typer.cli.get_docs_for_click(obj=command, ctx=context, name="ateks", title="CLI reference")


def on_files(files, config):
    """Add `cli.md` to the site, written fresh at each build."""
    from mkdocs.structure.files import File  # the docs extra's; the tests import only the above

    files.append(File.generated(config, "cli.md", content=cli_reference()))
    return files
