"""Every command example of README.md and docs/usage.md runs as written (issue 26): the commands are extracted from
the files' code blocks, so a changed example is tested as it now reads. Each file's examples run in order in one
folder (an example may read the file an earlier one wrote); a TOML block is the trade file ``study.toml`` the usage
guide's trade example reads."""

import shlex
from pathlib import Path

import pytest

from touchdown.cli import main

ROOT = Path(__file__).parent.parent
DOCUMENTS = ("README.md", "docs/usage.md")


def code_blocks(text: str) -> list[tuple[str, str]]:
    """(language, body) of each fenced code block of a Markdown text."""
    blocks, language, lines = [], None, []
    for line in text.splitlines():
        if line.startswith("```"):
            if language is None:
                language, lines = line[3:].strip(), []
            else:
                blocks.append((language, "\n".join(lines)))
                language = None
        elif language is not None:
            lines.append(line)
    return blocks


def commands(text: str) -> list[list[str]]:
    """The touchdown command lines of the unlabelled code blocks, continuation lines joined and comments dropped;
    'pip install . && touchdown predict' gives its touchdown part."""
    found = []
    for language, body in code_blocks(text):
        if language:
            continue
        for line in body.replace("\\\n", " ").splitlines():
            line = line.split("&&")[-1].strip()
            if line.startswith("touchdown "):
                found.append(shlex.split(line, comments=True)[1:])
    return found


def test_extraction_finds_the_examples():
    """The extraction itself: README's four examples and the quick start, and a continued line joined."""
    readme = commands((ROOT / "README.md").read_text())
    assert ["predict"] in readme and ["catalog", "show", "ryugu"] in readme
    usage = commands((ROOT / "docs/usage.md").read_text())
    continued = [argv for argv in usage if "mascot,minerva_ii_1" in argv and "--plot" in argv]
    assert continued and continued[0][-1] == "review.png"


@pytest.mark.parametrize("document", DOCUMENTS)
def test_every_documented_example_runs(document, tmp_path, monkeypatch, capsys):
    text = (ROOT / document).read_text()
    monkeypatch.chdir(tmp_path)
    for language, body in code_blocks(text):
        if language == "toml" and "[trade]" in body:
            (tmp_path / "study.toml").write_text(body + "\n")
    examples = commands(text)
    assert examples, f"no example found in {document}"
    for argv in examples:
        code = main(argv)
        out = capsys.readouterr()
        assert code == 0, f"{document}: touchdown {shlex.join(argv)} exited {code}: {out.err[-1500:]}"
