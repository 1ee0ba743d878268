"""The module's results are the CLI's (`hevsim ... --json`, compared to the last digit), its
overrides act as a written file does, and bad input raises hevsim.DataError with its place."""
import pathlib
import pickle
import shutil

import numpy as np
import pytest

import hevsim
from conftest import DATA, HERE, cli, cli_json, copy_vehicle


@pytest.fixture(scope="module")
def hev():
    return hevsim.load_vehicle("reference-hev")


def test_cycle_summary_equals_cli(hev):
    run = hevsim.run_cycle(hev, "nedc")
    assert run.summary == cli_json("cycle", "reference-hev", "nedc")
    assert run.summary["fuel_g"] > 0


def test_cycle_options_equal_cli(hev):
    run = hevsim.run_cycle(hev, "ece15x4", soc_start=0.5, engine_temp_c=90, dt_s=0.02, repeat=2, mass_kg=1800,
                           record=False)
    expect = cli_json("cycle", "reference-hev", "ece15x4", "--soc-start", 0.5, "--engine-temp-c", 90, "--dt-s", 0.02,
                      "--repeat", 2, "--mass-kg", 1800)
    assert run.summary == expect
    assert len(run.summary["repetitions"]) == 2
    assert run.series == {}


def test_conventional_car_equals_cli():
    run = hevsim.run_cycle(hevsim.load_vehicle("conventional-120kw"), "ece15x4")
    assert run.summary == cli_json("cycle", "conventional-120kw", "ece15x4")


def test_series_are_arrays_with_units(hev, tmp_path):
    run = hevsim.run_cycle(hev, "ece15x4")
    s = run.series
    for name in ("time_s", "speed_kmh", "soc", "battery_power_w", "engine_speed_rpm", "fuel_rate_g_s"):
        assert isinstance(s[name], np.ndarray) and s[name].dtype == np.float64
    # The same samples as the CLI's timeseries.csv (the same columns in its header, 10 Hz).
    cli("cycle", "reference-hev", "ece15x4", "--out", tmp_path)
    lines = (tmp_path / "timeseries.csv").read_text().splitlines()
    header = lines[0].split(",")
    assert header == list(s.keys())
    assert len(lines) - 1 == len(s["time_s"])
    assert np.all(np.diff(s["time_s"]) > 0)
    assert s["soc"][0] == pytest.approx(0.6, abs=1e-3)
    assert s["soc"][-1] == pytest.approx(run.summary["soc_end"], abs=1e-6)
    df = run.dataframe()
    assert list(df.columns) == header and len(df) == len(s["time_s"])


def test_cycle_as_csv_path_and_as_arrays(hev, tmp_path):
    t = np.arange(0.0, 61.0)
    v = np.concatenate([np.linspace(0, 50, 21), np.full(20, 50.0), np.linspace(50, 0, 20)])
    csv = tmp_path / "ramp.csv"
    csv.write_text("time_s,speed_kmh\n" + "".join(f"{a!r},{b!r}\n" for a, b in zip(t.tolist(), v.tolist())))
    from_file = hevsim.run_cycle(hev, csv, record=False).summary
    assert from_file == cli_json("cycle", "reference-hev", csv)
    from_arrays = hevsim.run_cycle(hev, (t, v), name="ramp", record=False).summary
    assert from_arrays == from_file
    from_mapping = hevsim.run_cycle(hev, {"time_s": t, "speed_kmh": v}, name="ramp", record=False).summary
    assert from_mapping == from_file


def test_overrides_act_as_a_written_file(tmp_path):
    # A copy of the vehicle with the values written into its files.
    car = copy_vehicle(tmp_path)
    battery = car / "battery.toml"
    text = battery.read_text()
    assert "parallel_strings = 2" in text
    battery.write_text(text.replace("parallel_strings = 2", "parallel_strings = 1"))
    written = hevsim.run_cycle(hevsim.load_vehicle(car), "ece15x4", record=False).summary
    overridden = hevsim.load_vehicle("reference-hev", overrides={"battery.parallel_strings": 1})
    assert overridden.overrides == {"battery.parallel_strings": 1.0}
    by_override = hevsim.run_cycle(overridden, "ece15x4", record=False).summary
    base = hevsim.run_cycle(hevsim.load_vehicle("reference-hev"), "ece15x4", record=False).summary
    assert by_override == written
    assert by_override["battery_energy_change_kj"] != base["battery_energy_change_kj"]
    # The body mass, a key of vehicle.toml itself, likewise.
    vt = car / "vehicle.toml"
    shutil.copy(DATA / "vehicles" / "reference-hev" / "battery.toml", battery)
    vtext = vt.read_text()
    assert "test_mass_kg = 1700.0" in vtext
    vt.write_text(vtext.replace("test_mass_kg = 1700.0", "test_mass_kg = 1550.0"))
    assert (hevsim.run_cycle(hevsim.load_vehicle(car), "ece15x4", record=False).summary ==
            hevsim.run_cycle(hevsim.load_vehicle("reference-hev", {"vehicle.body.test_mass_kg": 1550}), "ece15x4",
                             record=False).summary)


def test_fuel_equals_cli(hev):
    assert hevsim.fuel(hev, "ec-city", method="regression", soc=[0.5, 0.7]) == \
        cli_json("fuel", "reference-hev", "ec-city", "--method", "regression", "--soc", "0.5,0.7")
    assert hevsim.fuel(hev, "us-combined", method=["regression"], soc=[0.55, 0.65]) == \
        cli_json("fuel", "reference-hev", "us-combined", "--method", "regression", "--soc", "0.55,0.65")
    assert hevsim.fuel(hev, "nedc", soc=[0.5, 0.6, 0.7], engine_temp_c=90) == \
        cli_json("fuel", "reference-hev", "nedc", "--soc", "0.5,0.6,0.7", "--engine-temp-c", 90)


def test_fuel_matrix_equals_cli(hev):
    matrix = HERE / "fuel_matrix_small.toml"
    result = hevsim.fuel(hev, matrix=True, matrix_file=matrix)
    assert result == cli_json("fuel", "reference-hev", "--matrix", "--matrix-file", matrix)
    assert [e["name"] for e in result["entries"]] == ["city", "highway"] and len(result["combined"]) == 1
    assert hevsim.fuel(hev, "both", matrix_file=matrix, engine_temp_c=40) == \
        cli_json("fuel", "reference-hev", "both", "--matrix-file", matrix, "--engine-temp-c", 40)


def test_perf_equals_cli(hev):
    assert hevsim.perf(hev, "accel") == cli_json("perf", "reference-hev", "accel")
    assert hevsim.perf(hev, "accel", from_kmh=80, to_kmh=120, soc_start=0.5) == \
        cli_json("perf", "reference-hev", "--soc-start", 0.5, "accel", "--from", 80, "--to", 120)
    r = hevsim.perf(hev, "accel")
    assert r["reached"] is True and 5 < r["time_s"] < 15


@pytest.mark.parametrize("test", ["top-speed", "grade", "takeoff", "traction", "summary"])
def test_every_perf_test_equals_cli(hev, test):
    assert hevsim.perf(hev, test) == cli_json("perf", "reference-hev", test)


def test_perf_options_equal_cli(hev):
    assert hevsim.perf(hev, "grade", speed_kmh=60, mass_kg=1900, engine_temp_c=60, dt_s=0.02) == \
        cli_json("perf", "reference-hev", "--mass-kg", 1900, "--engine-temp-c", 60, "--dt-s", 0.02, "grade", "--speed", 60)


def test_transmission_equals_cli(hev):
    assert hevsim.transmission(hev) == cli_json("transmission", "reference-hev")
    assert hevsim.transmission(hev, diagram=True, engine_rpm=3000) == \
        cli_json("transmission", "reference-hev", "--diagram", "--engine-rpm", 3000)
    # Of the vehicle as loaded: an override of a tooth count moves the derived figures.
    other = hevsim.load_vehicle("reference-hev", {"transmission.planetary.1.z_ring": 80})
    assert hevsim.transmission(other) != hevsim.transmission(hev)


def test_lifted_limits_equal_cli():
    lifted = hevsim.load_vehicle("reference-hev", lift_limits=True)
    assert lifted.dimensioning is not None
    assert hevsim.run_cycle(lifted, "ece15x4", record=False).summary == \
        cli_json("cycle", "reference-hev", "ece15x4", "--lift-limits")
    accel = hevsim.perf(lifted, "accel")
    assert accel == cli_json("perf", "reference-hev", "--lift-limits", "accel")
    assert accel["time_s"] < hevsim.perf(hevsim.load_vehicle("reference-hev"), "accel")["time_s"]
    assert pickle.loads(pickle.dumps(lifted)).dimensioning == lifted.dimensioning
    e = _data_error(hevsim.load_vehicle, "reference-hev", {"battery.parallel_strings": 1}, lift_limits=True)
    assert e.key == "lift_limits"


def test_vehicle_is_immutable_and_pickles(hev):
    with pytest.raises(AttributeError):
        hev.name = "other"
    with pytest.raises(AttributeError):
        hev.anything = 1
    figures = hev.key_figures()
    figures.clear()  # a copy: the vehicle keeps its own
    assert hev.key_figures()
    car = hevsim.load_vehicle("reference-hev", {"battery.parallel_strings": 1})
    again = pickle.loads(pickle.dumps(car))
    assert again.overrides == car.overrides and again.file == car.file
    assert hevsim.run_cycle(again, "ece15x4", record=False).summary == \
        hevsim.run_cycle(car, "ece15x4", record=False).summary


def _data_error(fn, *args, **kwargs) -> hevsim.DataError:
    with pytest.raises(hevsim.DataError) as e:
        fn(*args, **kwargs)
    assert isinstance(e.value, ValueError)
    return e.value


def test_bad_override_path_names_it():
    e = _data_error(hevsim.load_vehicle, "reference-hev", {"battery.no_such_key": 1})
    assert e.key == "battery.no_such_key" and e.file is None
    assert "no key \"no_such_key\"" in str(e)
    e = _data_error(hevsim.load_vehicle, "reference-hev", {"wheels.radius": 1})
    assert e.key == "wheels.radius" and "ROLE one of" in str(e)


def test_refused_override_value_names_file_line_key():
    e = _data_error(hevsim.load_vehicle, "reference-hev", {"vehicle.body.test_mass_kg": -5})
    assert pathlib.Path(e.file).name == "vehicle.toml"
    lines = pathlib.Path(e.file).read_text().splitlines()
    assert "test_mass_kg" in lines[e.line - 1]
    assert e.key == "body.test_mass_kg" and "expected a number in [100, 100000]" in str(e)


def test_bad_file_names_file_line_key(tmp_path):
    car = copy_vehicle(tmp_path)
    battery = car / "battery.toml"
    battery.write_text(battery.read_text().replace("parallel_strings = 2", "parallel_strings = -3"))
    e = _data_error(hevsim.load_vehicle, car)
    assert e.file == str(battery) and e.key == "parallel_strings"
    assert "parallel_strings" in battery.read_text().splitlines()[e.line - 1]
    # The same message as the CLI's (exit code 2).
    p = cli("check", car, check=False)
    assert p.returncode == 2 and str(e) in p.stderr


def test_bad_cycle_arrays_and_arguments(hev):
    e = _data_error(hevsim.run_cycle, hev, ([0, 1, 1], [0, 5, 10]))  # time does not rise at sample 2
    assert e.file == "<arrays>" and e.line == 4 and e.key == "time_s"
    e = _data_error(hevsim.run_cycle, hev, ([0, 1, 2], [0, float("nan"), 10]))
    assert e.file == "<arrays>" and e.line == 3
    e = _data_error(hevsim.run_cycle, hev, "no_such_cycle")
    assert "no_such_cycle" in str(e)
    e = _data_error(hevsim.run_cycle, hev, "nedc", dt_s=0.5)
    assert e.key == "dt_s" and e.file is None
    e = _data_error(hevsim.run_cycle, hev, "nedc", soc_start=float("nan"))
    assert e.key == "soc_start"
    e = _data_error(hevsim.perf, hev, "sprint")
    assert e.key == "test"
    e = _data_error(hevsim.fuel, hev, "nedc", method="guess")
    assert e.key == "method"
    e = _data_error(hevsim.load_vehicle, "no-such-car")
    assert "no-such-car" in str(e)


def test_data_error_pickles_with_its_place():
    e = hevsim.DataError("a.toml:3: k: bad", "a.toml", 3, "k")
    f = pickle.loads(pickle.dumps(e))
    assert (str(f), f.file, f.line, f.key) == ("a.toml:3: k: bad", "a.toml", 3, "k")


def test_stub_and_docstrings_cover_the_public_api():
    import ast
    stub = pathlib.Path(hevsim.__file__).with_name("__init__.pyi")
    tree = ast.parse(stub.read_text())
    typed = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    assert set(hevsim.__all__) <= typed, set(hevsim.__all__) - typed
    for name in hevsim.__all__:
        assert getattr(hevsim, name).__doc__, f"hevsim.{name} has no docstring"
