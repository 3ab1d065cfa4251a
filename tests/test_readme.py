"""The README starts with the two commands, and .ci/run runs the second verbatim."""
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def readme_commands():
    text = (ROOT / "README.md").read_text()
    blocks = text.split("```sh\n")[1:3]
    return [b.split("\n```")[0].strip() for b in blocks]


def test_readme_starts_with_two_commands():
    text = (ROOT / "README.md").read_text()
    first_block = text.index("```sh")
    assert text[:first_block].strip() == "# deburr"
    main, tests = readme_commands()
    assert "deburr build" in main and "deburr simulate" in main
    assert "pytest" in tests


def test_ci_runs_the_readme_test_command():
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    assert readme_commands()[1] in ci


def test_readme_stays_short():
    """How to use the tool stays findable: the details live in docs/."""
    assert len((ROOT / "README.md").read_bytes()) < 10_000
