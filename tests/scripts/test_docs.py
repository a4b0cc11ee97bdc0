"""The documents a newcomer follows: the README's tour writes only into its own folder and every
solve in it writes its own plan; every document reference resolves inside the repository (no
pointer to a file that is not committed or to a path of some machine); every generator key is
documented in docs/FILES.md."""
import os
import re
import shlex
import subprocess

import pytest

SOURCE = os.environ.get("UAVRELAY_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("UAVRELAY_CLI")
OUTPUT_FLAGS = {"-o", "--output", "--out", "--log", "--report"}


def read(relative):
    with open(os.path.join(SOURCE, relative), encoding="utf-8") as f:
        return f.read()


def tour_commands():
    """The shell lines of the README's "A five-minute tour" block, with $B and $T expanded."""
    readme = read("README.md")
    section = readme.split("## A five-minute tour", 1)[1]
    block = section.split("```sh\n", 1)[1].split("```", 1)[0]
    setting = re.search(r"^T=(\S+)", block, re.M)
    assert setting, "the tour names no folder of its own (T=out/...)"
    folder = setting.group(1)
    lines = [line.split("#", 1)[0].strip() for line in block.splitlines()]
    commands = [line.replace("$T", folder) for line in lines if line.startswith("$B ")]
    return folder, commands, block.replace("$T", folder)


def outputs(command):
    """Every file or folder a tour command writes: flag values and `> file`."""
    words = shlex.split(command)
    found = [words[i + 1] for i, w in enumerate(words[:-1]) if w in OUTPUT_FLAGS]
    found += [words[i + 1] for i, w in enumerate(words[:-1]) if w == ">"]
    return found


def test_the_tour_writes_only_into_its_own_folder():
    folder, commands, block = tour_commands()
    assert folder.startswith("out/"), "the tour's folder must be under out/ (ignored by git)"
    assert commands, "no commands found in the tour"
    for command in commands:
        for target in outputs(command):
            assert target.startswith(folder + "/"), f"{command!r} writes {target!r}, outside {folder}/"
    # The Python lines too: every path they write is in the folder.
    for path in re.findall(r'(?:save|write)\("([^"]+)"\)', block) + re.findall(r"quickstart\.py (\S+)", block):
        assert path.startswith(folder + "/"), f"the tour's Python writes {path!r}, outside {folder}/"
    assert "docs/figures" not in " ".join(o for c in commands for o in outputs(c))


def test_every_solve_in_the_tour_writes_its_own_plan():
    _, commands, _ = tour_commands()
    solves = [c for c in commands if c.split()[1] == "solve" and "--list-settings" not in c]
    assert len(solves) >= 5
    plans = []
    for command in solves:
        words = shlex.split(command)
        assert "-o" in words, f"{command!r} has no -o: it would write the scenario's default plan name"
        plans.append(words[words.index("-o") + 1])
    assert len(set(plans)) == len(plans), f"two solves write the same plan: {plans}"


def documents():
    names = ["README.md"] + ["docs/" + n for n in sorted(os.listdir(os.path.join(SOURCE, "docs"))) if n.endswith(".md")]
    names += ["docs/results/" + n for n in sorted(os.listdir(os.path.join(SOURCE, "docs", "results")))
              if n.endswith(".md")]
    return names


@pytest.mark.parametrize("name", documents())
def test_document_references_resolve_inside_the_repository(name):
    text = read(name)
    for outside in ("FIGURES.md", "shared/paper", "shared/notes", "../shared", "/work/", "/root/", "/tmp/"):
        assert outside not in text, f"{name} points outside the repository: {outside!r}"
    for doc in set(re.findall(r"\bdocs/[A-Za-z_-]+\.md\b", text)):
        assert os.path.exists(os.path.join(SOURCE, doc)), f"{name} refers to {doc}, which does not exist"


def test_every_generator_key_is_documented():
    if not CLI:
        pytest.skip("UAVRELAY_CLI is not set (run the tests through ctest)")
    listing = subprocess.run([CLI, "generate", "--list"], capture_output=True, text=True, check=True).stdout
    keys = re.findall(r"^  (\w+) {2,}", listing.split("keys for --set", 1)[1], re.M)
    assert "rate_threshold_mbps" in keys
    files = read("docs/FILES.md")
    missing = [k for k in keys if f"`{k}`" not in files]
    assert not missing, f"docs/FILES.md does not document the generator keys {missing}"
    assert "`channel.rate_threshold_mbps`" in files
