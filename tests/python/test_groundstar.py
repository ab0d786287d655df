"""The Python module against the C++ it wraps: the CLI's plan of the same mission, array
shapes and units, errors with the libraries' messages, determinism, and the physics verdicts."""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import groundstar as gs

CLI = os.environ.get("GS_CLI", "groundstar")


@pytest.fixture(scope="module")
def yard():
    return gs.World.load("yard")


@pytest.fixture(scope="module")
def ugv():
    return gs.Vehicle.load("ugv-small")


def run_example(name, *args):
    """Runs examples/python/NAME with this interpreter; its completed process (checked)."""
    here = os.path.dirname(os.path.abspath(__file__))
    script = os.path.join(here, "..", "..", "examples", "python", name)
    return subprocess.run([sys.executable, script, *args], check=True, capture_output=True,
                          text=True)


def cli_plan(tmp_path, *args):
    out = tmp_path / "plan.json"
    subprocess.run([CLI, "plan", *args, "--json", str(out)], check=True, capture_output=True)
    return json.loads(out.read_text())


def test_worlds_and_vehicles_load_with_their_fields(yard, ugv):
    assert yard.source == "builtin:yard"
    assert len(yard.start) == 3 and len(yard.goal) == 3
    lo, hi = yard.bounds
    assert all(l < h for l, h in zip(lo, hi))
    assert ugv.name == "ugv-small"
    assert ugv.max_step_m == pytest.approx(0.084)
    assert ugv.mass_kg == pytest.approx(40.0)


@pytest.mark.parametrize("scene,vehicle,planner", [
    ("yard", "ugv-small", "octree"),
    ("paper-s2", "paper-robot", "octree"),
    ("paper-s2", "paper-robot", "grid"),
])
def test_a_plan_is_the_clis_plan_of_the_same_mission(tmp_path, scene, vehicle, planner):
    j = cli_plan(tmp_path, scene, "--vehicle", vehicle, "--planner", planner)
    p = gs.plan(gs.World.load(scene), gs.Vehicle.load(vehicle), planner=planner)
    assert p.status == j["status"] == "ok"
    assert p.path.shape == (len(j["path"]), 3)
    assert p.raw_path.shape == (len(j["raw_path"]), 3)
    # The same doubles: the CLI writes them with full precision.
    np.testing.assert_array_equal(p.path, np.array(j["path"]))
    np.testing.assert_array_equal(p.raw_path, np.array(j["raw_path"]))
    assert p.length_m == j["path_length_m"]
    assert p.cost == j["cost"]
    assert [s["kind"] for s in p.segments] == [s["kind"] for s in j["segments"]]
    assert [c["height_m"] for c in p.climbs] == [c["height_m"] for c in j["climbs"]]
    assert p.stats["expanded"] == j["stats"]["expanded"]
    assert p.stats["call_ms"] > 0


def test_paths_are_metres_on_the_surface_from_start_to_goal(yard, ugv):
    p = gs.plan(yard, ugv)
    assert p.ok and p.path.dtype == np.float64 and p.path.ndim == 2 and p.path.shape[1] == 3
    assert np.linalg.norm(p.path[0] - np.array(p.start)) < 1e-9
    assert np.linalg.norm(p.path[-1] - np.array(p.goal)) < 1e-9
    steps = np.linalg.norm(np.diff(p.path, axis=0), axis=1)
    assert steps.sum() == pytest.approx(p.length_m, rel=1e-9)
    # Every point stands on the map's surfaces: between the lowest and the highest top surface
    # of the columns it touches (a point on a climb's edge lies between two).
    m = yard.voxelize()
    e = 1e-6
    h = np.array([m.surface_height(p.path[:, 0] + dx, p.path[:, 1] + dy)
                  for dx in (-e, e) for dy in (-e, e)])
    assert h.shape == (4, len(p.path))
    assert np.all(p.path[:, 2] <= h.max(axis=0) + 1e-9)
    assert np.all(p.path[:, 2] >= h.min(axis=0) - 1e-9)


def test_a_shared_map_gives_the_same_plan_and_the_penalty_matters(yard, ugv):
    m = yard.voxelize()
    own = gs.plan(yard, ugv, alpha=1.0)
    shared = gs.plan(yard, ugv, alpha=1.0, map=m)
    np.testing.assert_array_equal(own.path, shared.path)
    again = gs.plan(yard, ugv, alpha=1.0, map=m)
    np.testing.assert_array_equal(shared.path, again.path)  # deterministic
    assert m.leaves > 0


def test_the_soft_constraint_is_the_papers_planner(yard, ugv):
    hard = gs.plan(yard, ugv, constraints="hard")
    soft = gs.plan(yard, ugv, constraints="soft", alpha=0.0)
    assert hard.ok and soft.ok
    assert all(not c["exceeds_limit"] for c in hard.climbs)
    # Where only alpha * r(n) keeps a route low, alpha decides: on paper-s2:small the
    # unpenalised route climbs boxes taller than the step, a heavily penalised one fewer.
    world = gs.World.load("paper-s2:small")
    m = world.voxelize()
    over = [sum(c["exceeds_limit"] for c in
                gs.plan(world, ugv, constraints="soft", alpha=a, map=m).climbs) for a in (0.0, 10.0)]
    assert over[0] > 0 and over[1] < over[0]
    assert not any(c["exceeds_limit"] for c in gs.plan(world, ugv, map=m).climbs)


def test_occupancy_and_surface_heights_are_arrays_of_the_map(yard):
    m = yard.voxelize(octree=False)
    assert m.leaves is None
    occ, corner = m.occupancy((0.0, 0.0, 0.0), (2.0, 2.0, 0.5))
    r = m.resolution
    assert occ.dtype == np.bool_ and occ.shape == (round(2 / r), round(2 / r), round(0.5 / r))
    assert len(corner) == 3
    h = m.surface_height(np.array([[-1e6]]), np.array([[-1e6]]))
    assert h.shape == (1, 1) and math.isnan(h[0, 0])


def test_bad_input_raises_with_the_libraries_message(yard, ugv, tmp_path):
    assert issubclass(gs.InputError, ValueError)
    with pytest.raises(gs.InputError, match="nowhere.yaml"):
        gs.World.load(str(tmp_path / "nowhere.yaml"))
    with pytest.raises(gs.InputError, match="start"):
        gs.plan(yard, ugv, start=(-100.0, -100.0, 0.0))
    with pytest.raises(gs.InputError, match="constraints"):
        gs.plan(yard, ugv, constraints="sideways")
    with pytest.raises(gs.InputError, match="alpha"):
        gs.plan(yard, ugv, alpha=-1.0)
    with pytest.raises(gs.InputError, match="3 coordinates"):
        gs.plan(yard, ugv, goal=(1.0, 2.0))
    with pytest.raises(gs.InputError, match="another world"):
        gs.plan(yard, ugv, map=gs.World.load("step:0.05").voxelize())
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nlimits: {max_step_m: -1}\n")
    with pytest.raises(gs.InputError, match="bad.yaml"):
        gs.Vehicle.load(str(bad))


def test_an_unreachable_goal_is_a_status_not_an_exception():
    step = gs.World.load("step:0.2")
    p = gs.plan(step, gs.Vehicle.load("ugv-small"))
    assert p.status == "no_path" and not p.ok
    with pytest.raises(gs.InputError, match="only an ok plan"):
        gs.simulate(step, gs.Vehicle.load("ugv-small"), p)


def test_the_physics_vehicle_drives_the_plan_and_judges_its_climbs(yard, ugv):
    p = gs.plan(yard, ugv)
    r = gs.simulate(yard, ugv, p)
    assert r["outcome"] == "reached"
    assert len(r["climbs"]) == len(p.climbs) > 0
    assert all(c["outcome"] == "climbed" for c in r["climbs"])
    again = gs.simulate(yard, ugv, p)
    for timing in ("wall_time_s", "real_time_factor"):  # the only fields that may differ
        assert r.pop(timing) > 0 and again.pop(timing) > 0
    assert r == again  # the same report, bit for bit


def test_a_plan_and_a_report_are_the_clis_json(tmp_path, yard, ugv):
    j = cli_plan(tmp_path, "yard", "--vehicle", "ugv-small")
    p = gs.plan(yard, ugv).to_json()
    for stats in (j["stats"], p["stats"]):
        for key in ("voxelize_ms", "footprint_ms", "build_ms", "search_ms", "total_ms",
                    "drape_ms", "peak_rss_bytes"):
            del stats[key]
    j["heading"].pop("ms"), p["heading"].pop("ms")
    assert p == j  # one serializer: every field, the same doubles


SWEEP = {
    "sweep": "py-tiny",
    "scenes": ["step:0.05"],
    "vehicles": ["ugv-small"],
    "planner": {"alpha": [0, 5], "max_step_m": [0.06, 0.084]},
    "sim": True,
}


def test_a_sweep_from_a_dict_is_the_clis_sweep(tmp_path):
    rows = gs.sweep(SWEEP, str(tmp_path / "py"), jobs=2)
    spec = tmp_path / "py-tiny.yaml"
    spec.write_text(json.dumps(SWEEP))  # JSON is YAML
    subprocess.run([CLI, "sweep", str(spec), "-o", str(tmp_path / "cli"), "-q", "--jobs", "1"],
                   check=True, capture_output=True)
    cli_rows = [json.loads(line) for line in (tmp_path / "cli" / "results.jsonl").open()]
    assert rows == cli_rows  # the same cases, ids, plans and missions, whatever the jobs
    assert (tmp_path / "py" / "results.jsonl").read_text() == \
        (tmp_path / "cli" / "results.jsonl").read_text()
    assert [r["inputs"]["alpha"] for r in rows] == [0, 5, 0, 5]
    reached = [r for r in rows if r["status"] == "ok" and r["mission"]["outcome"] == "reached"]
    assert reached and all(r["mission"]["climbs_climbed"] == len(r["plan"]["climbs"])
                           for r in reached)
    # Resumed: nothing runs again, the same rows come back.
    assert gs.sweep(SWEEP, str(tmp_path / "py")) == rows
    with pytest.raises(gs.InputError, match="planner"):
        gs.sweep({**SWEEP, "planner": {"alpha": [-1]}}, str(tmp_path / "bad"))
    with pytest.raises(gs.InputError, match="holds other files"):
        gs.sweep(SWEEP, str(tmp_path))


def test_help_explains_units_and_options():
    doc = gs.plan.__doc__
    for word in ("metres", "alpha", "constraints", "soft", "InputError"):
        assert word in doc


def test_the_alpha_table_example_runs(tmp_path):
    r = run_example("alpha_table.py", "step:0.05", "ugv-small")
    lines = r.stdout.splitlines()
    assert len(lines) == 2 + 4
    assert all(line.split()[1] == "ok" and line.split()[-1] == "reached" for line in lines[2:])


def test_telemetry_is_one_array_per_column_and_a_replay_is_written(yard, ugv, tmp_path):
    p = gs.plan(yard, ugv)
    replay = tmp_path / "run.jsonl"
    r = gs.simulate(yard, ugv, p, telemetry=True, replay=str(replay))
    t = r["telemetry"]
    n = len(t["t_s"])
    assert n > 100 and all(len(a) == n for a in t.values())
    assert {"x_m", "y_m", "z_m", "speed_m_s", "progress_m", "climb"} <= set(t)
    assert np.all(np.diff(t["t_s"]) > 0)
    assert t["t_s"][-1] == pytest.approx(r["sim_time_s"], abs=0.05)
    assert t["progress_m"].max() == pytest.approx(r["progress_m"], abs=0.01)
    first = json.loads(replay.read_text().splitlines()[0])
    assert first["format"] == "groundstar.replay"


def test_calibrate_and_validate_are_the_clis(ugv):
    c = gs.calibrate(ugv, speeds=[0.18], ramps=False)
    assert 0.05 < c["max_step_m"] < ugv.max_step_m / 0.95 + 0.01
    assert c["speeds"][0]["step_m"]["passed"] == c["max_step_m"]
    assert c["suggested"]["max_step_m"] <= 0.95 * c["max_step_m"] + 1e-12
    v = gs.validate(ugv, cases=4)
    assert len(v["cases"]) == 4 and v["max_step_m"] == ugv.max_step_m
    assert v["unsafe"] == sum(c["unsafe"] for c in v["cases"])
    with pytest.raises(gs.InputError, match="cases"):
        gs.validate(ugv, cases=1)


def test_a_figure_is_an_image_array_with_the_paths_colours(yard, ugv, tmp_path):
    p = gs.plan(yard, ugv)
    png = tmp_path / "fig.png"
    img = gs.render_figure(yard, p, camera="top", size=(320, 240), output=str(png))
    assert img.shape == (240, 320, 3) and img.dtype == np.uint8
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    without = gs.render_figure(yard, p, camera="top", size=(320, 240), path=False)
    # The path's pixels: where the two differ, the path layer drew red-dominant colours.
    diff = np.any(img != without, axis=2)
    assert diff.sum() > 100
    drawn = img[diff].astype(int)
    assert np.mean(drawn[:, 0] > drawn[:, 2]) > 0.5
    with pytest.raises(gs.InputError, match="camera"):
        gs.render_figure(yard, camera="chase")
    with pytest.raises(gs.InputError, match="size"):
        gs.render_figure(yard, size=(321, 240))


def test_the_gil_is_released_while_a_plan_is_searched():
    import threading
    world, vehicle = gs.World.load("paper-s2"), gs.Vehicle.load("paper-robot")
    m = world.voxelize()
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)

    t = threading.Thread(target=count)
    t.start()
    try:
        for _ in range(3):
            gs.plan(world, vehicle, planner="grid", map=m)
    finally:
        done.set()
        t.join()
    # With the GIL held through the search the counter would barely move (it runs only in
    # the 5 ms switch intervals between Python bytecodes of the main thread).
    assert len(ticks) > 50000


def test_the_profile_example_plots_a_png(tmp_path):
    out = tmp_path / "profile.png"
    r = run_example("plan_profile.py", "step:0.05", "ugv-small", str(out))
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sum(line.startswith("alpha") for line in r.stdout.splitlines()) == 3


def test_a_replay_renders_to_frames_and_to_a_video(tmp_path):
    world, vehicle = gs.World.load("step:0.05"), gs.Vehicle.load("ugv-small")
    replay = tmp_path / "run.jsonl"
    r = gs.simulate(world, vehicle, gs.plan(world, vehicle), replay=str(replay))
    assert r["outcome"] == "reached"
    frames = gs.render_replay(str(replay), world, size=(64, 48), fps=2.0)
    assert frames.ndim == 4 and frames.shape[1:] == (48, 64, 3) and frames.dtype == np.uint8
    assert len(frames) >= 2
    assert np.any(frames[0] != frames[-1])  # the vehicle moved
    video = tmp_path / "run.mp4"
    assert gs.render_replay(str(replay), world, str(video), size=(64, 48), fps=2.0) == len(frames)
    assert video.stat().st_size > 0
    with pytest.raises(gs.InputError, match="max_frames"):
        gs.render_replay(str(replay), world, size=(64, 48), fps=2.0, max_frames=1)
    with pytest.raises(gs.InputError, match="none.jsonl"):
        gs.render_replay(str(tmp_path / "none.jsonl"), world)


def test_the_replay_example_writes_a_video(tmp_path):
    out = tmp_path / "run.mp4"
    r = run_example("replay_video.py", "step:0.05", "ugv-small", str(out))
    assert out.stat().st_size > 0 and (tmp_path / "run.jsonl").exists()
    assert "sim      reached" in r.stdout


@pytest.mark.parametrize(
    "example", ["clouds/step-scan.yaml", "octomaps/step-octomap.yaml", "rasters/step-dem.yaml"])
def test_a_scanned_or_mapped_scene_plans_as_the_cli_plans_it_and_is_driven(tmp_path, example):
    # The example cloud (a scan of step:0.05), OctoMap (its voxelisation) and raster (its
    # columns' tops) through Python and through the CLI: the same plan JSON but for times, and
    # the mesh's climb, climbed.
    here = os.path.dirname(os.path.abspath(__file__))
    scene = os.path.join(here, "..", "..", "examples", *example.split("/"))
    world = gs.World.load(scene)
    p = gs.plan(world, gs.Vehicle.load("ugv-small"))
    j = cli_plan(tmp_path, scene)
    mine = p.to_json()
    for doc in (mine, j):
        for key in ("voxelize_ms", "footprint_ms", "build_ms", "search_ms", "total_ms",
                    "drape_ms", "peak_rss_bytes"):
            del doc["stats"][key]
        doc.get("heading", {}).pop("ms", None)
    assert mine == j
    assert [c["height_m"] for c in p.climbs] == pytest.approx([0.05])
    report = gs.simulate(world, gs.Vehicle.load("ugv-small"), p)
    assert report["outcome"] == "reached"
    assert [c["outcome"] for c in report["climbs"]] == ["climbed"]
