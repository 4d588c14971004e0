"""make refuses a variable it would ignore, and its run variables are the launcher's options."""

import re
import subprocess

from harness import ROOT

from shipvib_control.graph.launcher import LAUNCHER_MAKE_VARIABLES, OPTIONS


def make_variables(name: str) -> list[str]:
    text = (ROOT / "Makefile").read_text()
    return re.search(rf"^{name} := (.*)$", text, re.M).group(1).split()


def test_a_misspelt_variable_is_refused_with_the_closest_name():
    result = subprocess.run(["make", "-n", "run", "HEADNIG=135"], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert result.returncode != 0
    assert "unknown variable HEADNIG; did you mean HEADING?" in result.stderr
    result = subprocess.run(["make", "-n", "run", "HEADING=135"], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert result.returncode == 0 and "--heading 135" in result.stdout, result.stderr


def test_every_run_variable_maps_to_a_launcher_option_and_back():
    from_options = {o.make_variable for o in OPTIONS if o.make_variable} | set(LAUNCHER_MAKE_VARIABLES)
    assert set(make_variables("RUN_VARS")) == from_options
    text = (ROOT / "Makefile").read_text()
    flags = {o.make_variable: o.flag for o in OPTIONS if o.make_variable} | LAUNCHER_MAKE_VARIABLES
    for variable, flag in flags.items():
        forms = (f"{flag} $({variable})", f'{flag} "$({variable})"', f"{flag} $(f)")
        assert any(form in text for form in forms), (variable, flag)


def test_view_is_empty_0_or_1_and_anything_else_is_refused_before_the_shell_sees_it():
    for view in ("1; echo INJECTED", "1 2", "1 1", "2", "yes"):
        result = subprocess.run(["make", "-n", "run", f"VIEW={view}"], cwd=ROOT, capture_output=True, text=True,
                                timeout=60)
        assert result.returncode != 0, view
        assert f"VIEW must be empty, 0 or 1, got '{view}'" in result.stderr, result.stderr
        assert "INJECTED" not in result.stdout and "run_graph.sh" not in result.stdout
    for view, args in (("1", "--view 1 "), ("0", "--view 0 "), ("", "")):
        result = subprocess.run(["make", "-n", "run", f"VIEW={view}"], cwd=ROOT, capture_output=True, text=True,
                                timeout=60)
        assert result.returncode == 0, result.stderr
        (line,) = [x for x in result.stdout.splitlines() if "run_graph.sh" in x]
        assert (args in line) if view else ("--view" not in line), line
