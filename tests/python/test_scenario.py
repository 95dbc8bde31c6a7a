"""rftaxis.Scenario: read, overridden and reported exactly as the CLI reads --scenario/--set."""

import pytest

import rftaxis


def cli_error(cli, *args) -> str:
    """The message after 'error: ' of a CLI run that must exit 2."""
    r = cli.run(*args, check=False)
    assert r.returncode == 2, r.stderr
    line = [l for l in r.stderr.splitlines() if l.startswith("error: ")][-1]
    return line[len("error: "):]


def test_load_default_and_properties(open_space):
    s = rftaxis.Scenario.load(open_space)
    assert s.source == str(open_space)
    assert s.seed == 11 and s.dimensions == 2
    assert s.algorithm == "fdsa/central_difference"
    assert s.node_names == ["target"]
    assert s.bounds == ((0.0, 0.0, 0.0), (40.0, 40.0, 0.0))
    d = rftaxis.Scenario.default()
    assert d.source == "<built-in default>"
    assert "Scenario" in repr(d)


def test_with_overrides_mapping_and_list_agree(open_space):
    s = rftaxis.Scenario.load(open_space)
    a = s.with_overrides({"taxis.algorithm": "continuous", "taxis.continuous.window_m": 2.5, "radio.noise_sigma_db": 1})
    b = s.with_overrides(["taxis.algorithm=continuous", "taxis.continuous.window_m=2.5", "radio.noise_sigma_db=1"])
    assert a.algorithm == "continuous" and s.algorithm.startswith("fdsa")  # s itself unchanged
    assert a.overrides == b.overrides == ["taxis.algorithm=continuous", "taxis.continuous.window_m=2.5",
                                          "radio.noise_sigma_db=1"]
    assert a.to_yaml() == b.to_yaml()
    # chained overrides append, later ones win
    c = a.with_overrides({"taxis.algorithm": "spsa"})
    assert c.algorithm == "spsa" and len(c.overrides) == 4


def test_to_yaml_round_trip_gives_the_same_scenario(open_space):
    s = rftaxis.Scenario.load(open_space).with_overrides({"taxis.algorithm": "continuous", "seed": 5})
    back = rftaxis.Scenario.from_yaml(s.to_yaml(), source=s.source)
    assert back.seed == 5 and back.algorithm == "continuous"
    assert back.to_yaml() == s.to_yaml()
    one = rftaxis.simulate(s, runs=2, frame=False).summary
    two = rftaxis.simulate(back, runs=2, frame=False).summary
    assert one == two


def test_unknown_key_raises_config_error_naming_it(cli, tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text("seed: 3\nworld: {bounds: {min: [0, 0], max: [10, 10]}}\nnodes:\n  - {name: a, position: [5, 5]}\n"
                 "taxis:\n  algorithmm: spsa\n")
    with pytest.raises(rftaxis.ConfigError) as e:
        rftaxis.Scenario.load(f)
    assert e.value.key == "taxis.algorithmm" and e.value.line == 6 and e.value.file == str(f)
    assert e.value.reason == "unknown key"
    assert str(e.value) == f"{f}:6: taxis.algorithmm: unknown key"
    # exactly the CLI's message
    assert str(e.value) == cli_error(cli, "simulate", "--scenario", f, "--runs", 1, "--quiet")
    assert isinstance(e.value, rftaxis.Error) and isinstance(e.value, RuntimeError)


def test_bad_override_value_is_the_clis_message(cli, open_space):
    s = rftaxis.Scenario.load(open_space)
    with pytest.raises(rftaxis.ConfigError) as e:
        s.with_overrides({"taxis.algorithm": "nonsense"})
    assert e.value.key == "taxis.algorithm"
    assert str(e.value) == cli_error(cli, "simulate", "--scenario", open_space, "--set", "taxis.algorithm=nonsense",
                                     "--runs", 1, "--quiet")
    with pytest.raises(rftaxis.ConfigError) as e:
        s.with_overrides({"taxis.nosuchkey": 1})
    assert "taxis.nosuchkey" in str(e.value)


def test_yaml_syntax_error_and_missing_file(tmp_path):
    with pytest.raises(rftaxis.ConfigError) as e:
        rftaxis.Scenario.from_yaml("seed: [1, 2\n", source="mine.yaml")
    assert str(e.value).startswith("mine.yaml:") and e.value.key == "<yaml>"
    missing = tmp_path / "nope.yaml"
    with pytest.raises(rftaxis.ConfigError) as e:
        rftaxis.Scenario.load(missing)
    assert str(e.value) == f"{missing}: <file>: cannot open scenario file"


def test_override_value_types_are_written_as_yaml(open_space):
    s = rftaxis.Scenario.load(open_space).with_overrides(
        {"robot.start": [10, 12.5], "taxis.gains": {"a": 2.0, "A": 5}, "radio.packet_loss": 0.0})
    y = s.to_yaml()
    assert "10" in y and "12.5" in y
    with pytest.raises(TypeError):
        s.with_overrides({"seed": object()})
    with pytest.raises(TypeError):
        s.with_overrides("seed=1")  # a str is not a list of overrides


def test_from_yaml_reads_relative_files_from_the_source_folder(source_dir):
    flat = source_dir / "examples" / "flat.yaml"  # world.map: a relative path to a map_server map
    text = flat.read_text()
    s = rftaxis.Scenario.from_yaml(text, source=str(flat))
    assert s.to_yaml() == rftaxis.Scenario.load(flat).to_yaml()
    with pytest.raises(rftaxis.ConfigError) as e:
        rftaxis.Scenario.from_yaml(text)  # "<python>": no folder to read the map from
    assert e.value.key == "world.map" and "cannot open map file" in e.value.reason
