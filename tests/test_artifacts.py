"""The artifact registry (granular1d.pipeline.artifacts): read strictly, and the rules held
to it, so that no step of adding a figure can be forgotten without an error."""
from pathlib import Path

import pytest

from granular1d.errors import ConfigError
from granular1d.pipeline import artifacts

ROOT = Path(__file__).resolve().parents[1]
REGISTRY = {"fig9": {"outputs": ["figures/fig9.png", "figures/fig9.pdf", "tables/fig9.csv"],
                     "shows": "Fig. 9"}}


@pytest.fixture
def caption(tmp_path):
    path = tmp_path / "fig9.rst"
    path.write_text("Fig. 9.\n")
    return str(path)


def written(caption, **more):
    """{rule: {output: caption}} of a workflow with fig9 right, and `more` rules."""
    return {"fig9": {"figures/fig9.png": caption, "figures/fig9.pdf": None,
                     "tables/fig9.csv": None},
            "simulate": {"runs/{scene}/{case}/seed{seed}.h5": None}, **more}


def problems(*args, **kwargs):
    try:
        artifacts.check(*args, **kwargs)
    except ConfigError as err:
        return str(err)
    return ""


def test_the_projects_registry_loads():
    registry = artifacts.load(ROOT / artifacts.REGISTRY)
    assert "fig1" in registry and "report" in registry


@pytest.mark.parametrize("text, message", [
    ("fig9: {outputs: [figures/fig9.png]}", "fig9: keys ['outputs']; allowed: exactly"),
    ("fig9: {outputs: [figures/a.png], shows: x, caption: y}", "fig9: keys ['caption'"),
    ("fig9: {outputs: figures/a.png, shows: x}", "fig9.outputs: a list of paths"),
    ("fig9: {outputs: [results/a.png], shows: x}", "fig9.outputs: a list of paths under"),
    ("fig9: {outputs: [figures/a.png], shows: ''}", "fig9.shows: one line of text"),
    ("fig9: {outputs: [a], shows: x}\nfig9: {outputs: [b], shows: y}", "'fig9' given twice"),
    ("[fig9]", "a mapping of artifact names"),
])
def test_a_bad_registry_is_refused_naming_the_entry(tmp_path, text, message):
    path = tmp_path / "artifacts.yaml"
    path.write_text(text + "\n")
    with pytest.raises(ConfigError, match=r"^" + str(path)) as err:
        artifacts.load(path)
    assert message in str(err.value)


def test_rules_that_match_the_registry_pass(caption):
    assert problems(REGISTRY, written(caption)) == ""


def test_a_rule_left_out_of_the_registry_is_an_error_unless_exempt(caption):
    rules = written(caption, fig10={"figures/fig10.png": caption, "tables/fig10.csv": None})
    assert "rule fig10 writes figures/fig10.png, tables/fig10.csv but is no artifact" in \
        problems(REGISTRY, rules)
    assert problems(REGISTRY, rules, exempt={"fig10"}) == ""


def test_an_artifact_without_its_rule_or_its_outputs_is_an_error(caption):
    assert "fig8: no rule of that name" in problems(
        {**REGISTRY, "fig8": {"outputs": ["figures/fig8.png"], "shows": "Fig. 8"}},
        written(caption))
    rules = written(caption)
    del rules["fig9"]["tables/fig9.csv"]
    assert "fig9.outputs differ from rule fig9's" in problems(REGISTRY, rules)


def test_a_figure_needs_a_caption_file(caption, tmp_path):
    assert "rule fig9: figures/fig9.png has no caption: write workflow/report/fig9.rst" in \
        problems(REGISTRY, written(None))
    missing = str(tmp_path / "none.rst")
    assert f"rule fig9: caption {missing} of figures/fig9.png: no such file" in \
        problems(REGISTRY, written(missing))
