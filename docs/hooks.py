"""mkdocs hook: the command-line reference, written from crowdnav's own argument parsers."""

from __future__ import annotations

MARKER = "<!-- crowdnav-cli -->"


def cli_reference() -> str:
    from crowdnav.cli.main import build_parsers

    parser, commands = build_parsers()
    parts = ["```text", parser.format_help().rstrip(), "```"]
    for name, command in commands.items():
        parts += [f"\n## crowdnav {name}\n", "```text", command.format_help().rstrip(), "```"]
    return "\n".join(parts)


def on_page_markdown(markdown: str, **_: object) -> str:
    return markdown.replace(MARKER, cli_reference()) if MARKER in markdown else markdown


def on_files(files, config, **_: object):
    """The figures RESULTS.md and BENCHMARKS.md show (results/ at the repository's root), so that
    their pages in the site find them under the same paths."""
    from pathlib import Path

    from mkdocs.structure.files import File

    root = Path(config["config_file_path"]).parent
    for figure in sorted((root / "results").rglob("*.png")):
        files.append(File(str(figure.relative_to(root)), str(root), config["site_dir"], config["use_directory_urls"]))
    return files
