"""Every C++ exception arrives as a Python exception with the same message."""

import errno

import pytest

import ofnav


def test_a_missing_file_is_file_not_found(tmp_path):
    missing = tmp_path / "nope.yaml"
    with pytest.raises(FileNotFoundError) as info:
        ofnav.load_map(missing)
    assert info.value.errno == errno.ENOENT
    assert info.value.file == str(missing)
    assert str(info.value) == f"{missing}: cannot open: file does not exist"
    with pytest.raises(FileNotFoundError):
        ofnav.load_scenario(missing)
    with pytest.raises(FileNotFoundError):
        ofnav.load_model(missing)
    folder = tmp_path / "folder.yaml"
    folder.mkdir()
    with pytest.raises(IsADirectoryError, match="it is a directory"):
        ofnav.load_map(folder)


def test_a_format_error_carries_file_and_line(tmp_path):
    bad = tmp_path / "bad.map"
    bad.write_text("type octile\nheight 2\nwidth x\nmap\n..\n..\n")
    with pytest.raises(ofnav.FormatError) as info:
        ofnav.load_map(bad)
    e = info.value
    assert isinstance(e, ValueError)
    assert e.file == str(bad)
    assert e.line == 3 and e.location.startswith("line 3")
    assert str(e).startswith(f"{bad}: line 3: ")
    assert "'x'" in str(e)


def test_a_scenario_with_an_unknown_key_names_it(tmp_path, source_dir):
    scenario = tmp_path / "s.yaml"
    scenario.write_text(f"map:\n  file: {source_dir / 'maps' / 'office.yaml'}\nrobott:\n  radius_m: 0.2\n")
    with pytest.raises(ofnav.FormatError, match="robott") as info:
        ofnav.load_scenario(scenario)
    assert info.value.line == 3


def test_a_bad_model_file_is_a_format_error(tmp_path):
    model = tmp_path / "m.ofnn"
    model.write_bytes(b"NOTAMODEL" * 10)
    with pytest.raises(ofnav.FormatError, match="magic"):
        ofnav.load_model(model)


def test_bad_values_are_value_errors(source_dir):
    scenario = ofnav.load_scenario(source_dir / "scenarios" / "s1.yaml")
    with pytest.raises(ValueError, match="unknown controller"):
        ofnav.run_episode(scenario, 1, config="astar+nothing")
    with pytest.raises(ValueError, match="runs must be at least 1"):
        ofnav.evaluate(scenario, runs=0)
    with pytest.raises(ValueError, match="threads"):
        ofnav.evaluate(scenario, runs=1, threads=-1)
    with pytest.raises(TypeError):
        ofnav.run_episode(scenario, -1)  # a run seed is unsigned
    with pytest.raises(ValueError, match="oracle"):
        ofnav.evaluate(ofnav.load_scenario(source_dir / "scenarios" / "s2_reflect.yaml"),
                       ["improved-astar+oracle"], runs=1)
