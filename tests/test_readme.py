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


def test_readme_says_how_to_find_the_commands():
    """After the first command, `deburr` and `pythonfmu` are in .venv/bin: the line after
    the commands says to activate it, docs/swap.md starts so, and it finds both."""
    import subprocess
    text = (ROOT / "README.md").read_text()
    after = " ".join(text.split("```")[4].split())
    assert "Then `. .venv/bin/activate` puts `deburr` and `pythonfmu` on the PATH" in after
    swap = (ROOT / "docs" / "swap.md").read_text()
    assert swap.split("```sh\n")[1].startswith(". .venv/bin/activate\n")
    if not (ROOT / ".venv" / "bin" / "activate").exists():
        return                                # tests run from another environment
    r = subprocess.run(["bash", "-c", ". .venv/bin/activate && command -v deburr pythonfmu"],
                       cwd=ROOT, env={"PATH": "/usr/bin:/bin"}, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert [line.rsplit("/", 1)[1] for line in r.stdout.split()] == ["deburr", "pythonfmu"]
