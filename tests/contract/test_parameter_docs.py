"""docs/parameters.md is what the schema generates (regenerate with `make docs`)."""

from harness import ROOT

from shipvib_control.graph.parameter_docs import render


def test_the_committed_parameter_reference_is_the_generated_one():
    committed = (ROOT / "docs" / "parameters.md").read_text()
    assert committed == render(), "docs/parameters.md is out of date: run `make docs`"
