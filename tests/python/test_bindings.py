"""The Python module's bindings: every class and function, its errors, and the numpy boundary.

Run: TANGENT_PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python/test_bindings.py
"""
import gc
import os
import subprocess

import numpy as np
import pytest

import tangent
from conftest import (AIR_HOCKEY, FR3, FR3_FILTER, FR3_Q0, FR3_TABLETOP, IIWA, IIWA_FILTER, IIWA_Q0, REPO, data)

TANGENT_BIN = os.environ.get("TANGENT_BIN", os.path.join(REPO, "build", "tools", "tangent"))


# ---- the module

def test_every_public_name_is_exported():
    from tangent import _tangent
    public = {n for n in dir(_tangent) if not n.startswith("_")}
    assert public == set(tangent.__all__)
    assert tangent.__version__.count(".") == 2


def test_error_is_a_value_error_with_diagnostics(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("format: tangent/constraints\nversion: 1\nmargin: -0.5\nplanes:\n  - {name: t, normal: [0, 0, 2], offset: 0}\n")
    with pytest.raises(tangent.Error) as e:
        tangent.ConstraintSet.load(str(bad))
    assert isinstance(e.value, ValueError)
    lines = str(e.value).splitlines()
    assert len(lines) == len(e.value.diagnostics) >= 2
    files = {d[0] for d in e.value.diagnostics}
    assert files == {str(bad)}
    keys = [d[3] for d in e.value.diagnostics]
    assert "margin" in keys and any(k.startswith("planes[0]") for k in keys)
    margin = e.value.diagnostics[keys.index("margin")]
    assert margin[1] == 3  # the line of `margin:`
    assert lines[keys.index("margin")].startswith(f"{bad}:3:")


# ---- the numpy boundary

@pytest.mark.parametrize("q, error, text", [
    (np.zeros(7, dtype=np.int64), TypeError, "q: expected float64, got int64"),
    (np.zeros(7, dtype=np.float32), TypeError, "q: expected float64, got float32"),
    (np.zeros(7, dtype=">f8"), TypeError, "q: expected float64"),
    (np.zeros(6), ValueError, "q: expected 7 entries, got 6"),
    (np.zeros((7, 1)), ValueError, "q: expected a 1-D array, got 2 dimensions"),
    (np.zeros(14)[::2], ValueError, "q: array is not contiguous"),
    (np.array([0, 0, 0, np.nan, 0, 0, 0.0]), ValueError, "q: entry 3 is NaN"),
    (np.array([0, 0, 0, 0, 0, np.inf, 0.0]), ValueError, "q: entry 5 is infinite"),
    ("0,0,0", TypeError, "q: expected a numpy float64 array, got str"),
])
def test_step_refuses_bad_arrays_by_name(fr3_filter, q, error, text):
    with pytest.raises(error, match=text.replace("(", r"\(")):
        fr3_filter.step(q, np.zeros(7))


def test_step_refuses_a_bad_policy_action_and_bad_out(fr3_filter):
    q = np.array(FR3_Q0)
    with pytest.raises(ValueError, match="dq_policy: entry 0 is NaN"):
        fr3_filter.step(q, np.array([np.nan] + [0.0] * 6))
    with pytest.raises(ValueError, match="out: array is read-only"):
        out = np.zeros(7)
        out.flags.writeable = False
        fr3_filter.step(q, np.zeros(7), out=out)
    with pytest.raises(ValueError, match="out: expected a 1-D array of 7"):
        fr3_filter.step(q, np.zeros(7), out=np.zeros(6))
    with pytest.raises(ValueError, match="now"):
        fr3_filter.step(q, np.zeros(7), action_time=1.0)
    with pytest.raises(ValueError, match="now: must be finite"):
        fr3_filter.step(q, np.zeros(7), now=float("nan"))


def test_lists_are_accepted_and_arrays_are_read_in_place(fr3_filter):
    dq_list, _ = fr3_filter.step(list(FR3_Q0), [0.1] * 7)
    q = np.array(FR3_Q0)
    out = np.full(7, 99.0)
    dq, status = fr3_filter.step(q, np.full(7, 0.1), out=out)
    assert dq is out  # written into the caller's array
    np.testing.assert_array_equal(dq, dq_list)
    assert status.status in (tangent.FilterStatus.ok, tangent.FilterStatus.scaled)


# ---- RobotModel

def test_robot_model_from_config_and_urdf(fr3):
    assert fr3.name == "fr3" and fr3.dof == 7
    assert fr3.joint_names == [f"fr3_joint{i}" for i in range(1, 8)]
    assert np.all(fr3.lower < fr3.upper) and np.all(fr3.velocity_limits > 0)
    assert fr3.spheres is not None and fr3.spheres.sphere_count > 20
    assert fr3.scene_links and "fr3_hand" in fr3.scene_links
    urdf = tangent.RobotModel(data("robots", "fr3", "fr3.urdf"), tip_link="fr3_hand")
    assert urdf.dof == 7 and urdf.spheres is None and urdf.scene_links is None
    np.testing.assert_allclose(urdf.fk(FR3_Q0, "fr3_link7"), fr3.fk(FR3_Q0, "fr3_link7"), atol=1e-12)
    with pytest.raises(tangent.Error, match="nope.yaml"):
        tangent.RobotModel("/nonexistent/nope.yaml")


def test_forward_kinematics_and_jacobian_against_finite_differences(fr3):
    rng = np.random.default_rng(7)
    for _ in range(5):
        q = fr3.lower + (fr3.upper - fr3.lower) * rng.uniform(0.1, 0.9, fr3.dof)
        poses = fr3.link_poses(q)
        T = fr3.fk(q)
        np.testing.assert_allclose(T, poses[fr3.tip_link], atol=1e-12)
        R = T[:3, :3]
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
        point = np.array([0.01, -0.02, 0.05])
        J = fr3.point_jacobian(q, "fr3_link6", point)
        assert J.shape == (3, 7)
        h = 1e-6
        for j in range(7):
            e = np.zeros(7)
            e[j] = h
            p_plus = fr3.fk(q + e, "fr3_link6") @ np.append(point, 1)
            p_minus = fr3.fk(q - e, "fr3_link6") @ np.append(point, 1)
            np.testing.assert_allclose(J[:, j], (p_plus - p_minus)[:3] / (2 * h), atol=1e-7)


def test_sphere_centers_are_the_cover_moved_by_fk(fr3):
    q = np.array(FR3_Q0)
    centers, radii, links = fr3.sphere_centers(q)
    assert centers.shape == (fr3.spheres.sphere_count, 3) and radii.shape == (len(links),)
    i = 0
    for ls in fr3.spheres.links:
        T = fr3.fk(q, ls.link)
        expect = ls.centers @ T[:3, :3].T + T[:3, 3]
        np.testing.assert_allclose(centers[i:i + len(ls)], expect, atol=1e-12)
        np.testing.assert_array_equal(radii[i:i + len(ls)], ls.radii)
        assert links[i:i + len(ls)] == [ls.link] * len(ls)
        i += len(ls)
    urdf = tangent.RobotModel(data("robots", "fr3", "fr3.urdf"), tip_link="fr3_hand")
    with pytest.raises(tangent.Error, match="no sphere cover"):
        urdf.sphere_centers(q)


def test_robot_check_and_unknown_links(fr3):
    assert fr3.check(FR3_Q0) == ""
    q = np.array(FR3_Q0)
    q[3] = 5.0
    assert "fr3_joint4" in fr3.check(q)
    q[3] = np.nan
    assert fr3.check(q) != ""  # check() reports NaN instead of raising: it is the question asked
    with pytest.raises(KeyError, match="no link 'fr3_link99'"):
        fr3.fk(FR3_Q0, "fr3_link99")


# ---- SphereCover

def test_sphere_cover_round_trip_and_errors(tmp_path, fr3):
    cover = fr3.spheres
    path = tmp_path / "c.yaml"
    cover.save(str(path))
    again = tangent.SphereCover.load(str(path))
    assert again.to_yaml() == cover.to_yaml()
    assert [l.link for l in again.links] == [l.link for l in cover.links]
    bad = cover.to_yaml().replace("radius: ", "radius: -", 1)
    with pytest.raises(tangent.Error, match=r"<string>:\d+:\d+: links\[0\]"):
        tangent.SphereCover.from_yaml(bad)
    made = tangent.SphereCover("fr3", 0.001, [tangent.LinkSpheres("fr3_hand", np.zeros((2, 3)), [0.05, 0.04])])
    assert made.sphere_count == 2
    reread = tangent.SphereCover.from_yaml(made.to_yaml())
    np.testing.assert_array_equal(reread.links[0].radii, [0.05, 0.04])
    with pytest.raises(ValueError, match="radii: entry 1 is not > 0"):
        tangent.LinkSpheres("fr3_hand", np.zeros((2, 3)), [0.05, 0.0])
    with pytest.raises(ValueError, match=r"centers: expected shape \(N, 3\)"):
        tangent.LinkSpheres("fr3_hand", np.zeros((2, 2)), [0.05, 0.04])
    with pytest.raises(KeyError):
        fr3.spheres = made.__class__("fr3", 0.0, [tangent.LinkSpheres("no_link", np.zeros((1, 3)), [0.1])])


def test_sphere_fit_covers_a_link_and_reports_progress():
    robot = tangent.RobotModel(data("robots", "fr3", "fr3.yaml"))
    seen = []
    cover = tangent.SphereCover.fit(robot, max_spheres_per_link=3, max_spheres_total=3, links=["fr3_link3"],
                                    progress=lambda done, total, link: seen.append((done, total, link)))
    assert [l.link for l in cover.links] == ["fr3_link3"] and 1 <= cover.sphere_count <= 3
    assert seen == [(0, 1, "fr3_link3")]  # called as each link starts
    stats = cover.stats[0]
    assert stats["coverage"] >= 0.999 and stats["max_gap_m"] <= 0.001
    scored = cover.score(robot)
    assert scored[0]["link"] == "fr3_link3" and scored[0]["coverage"] >= 0.999
    # a cover too small leaves most of the mesh outside: score() says so
    small = tangent.SphereCover("fr3", 0.001, [tangent.LinkSpheres("fr3_link3", cover.links[0].centers,
                                                                   cover.links[0].radii * 0.5)])
    assert small.score(robot)[0]["coverage"] < 0.9


# ---- ConstraintSet

def test_constraint_set_load_save_round_trip(tmp_path):
    cs = tangent.ConstraintSet.load(FR3_TABLETOP)
    assert cs.margin_m == 0.02 and [p.name for p in cs.planes] == ["table"] and cs.boxes[0].name == "crate"
    np.testing.assert_array_equal(cs.boxes[0].size_m, [0.2, 0.2, 0.2])
    np.testing.assert_array_equal(cs.workspace.min_m, [-0.6, -0.9, -0.2])
    out = tmp_path / "c.yaml"
    cs.save(str(out))
    assert tangent.ConstraintSet.load(str(out)).to_yaml() == cs.to_yaml()


def test_constraint_set_built_in_python_validates_like_a_file(tmp_path):
    R = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    cs = tangent.ConstraintSet(margin_m=0.03, workspace=tangent.Workspace([-1, -1, 0], [1, 1, 1.5]),
                               planes=[tangent.Plane("table", [0, 0, 1], 0.0)])
    cs.add_box(tangent.Box("bottle", [0.5, 0.1, 0.1], [0.07, 0.07, 0.2], R_base_box=R, id=4))
    assert cs.validate() == []
    path = tmp_path / "py.yaml"
    cs.save(str(path))
    back = tangent.ConstraintSet.load(str(path))
    np.testing.assert_array_equal(back.boxes[0].R_base_box, R)
    assert back.boxes[0].id == 4 and back.margin_m == 0.03
    # each field keeps what it was given; a set that breaks the reader's rules says which rule
    ws = cs.workspace
    ws.min_m = [2, -1, 0]
    cs.workspace = ws
    problems = cs.validate()
    assert len(problems) == 1 and "workspace" in problems[0]
    # and the setters refuse what could never be valid
    box = cs.boxes[0]
    with pytest.raises(ValueError, match="R_base_box: not a rotation"):
        box.R_base_box = np.diag([1.0, 1.0, -1.0])
    with pytest.raises(ValueError, match="center_m: entry 2 is NaN"):
        box.center_m = [0, 0, np.nan]
    with pytest.raises(ValueError, match="size_m"):
        tangent.Box("b", [0, 0, 0], [-0.1, 0.1, 0.1])
    with pytest.raises(ValueError, match="unit length"):
        tangent.Plane("p", [0, 0, 2], 0)
    with pytest.raises(ValueError, match="margin_m: must be finite"):
        cs.margin_m = float("nan")


def test_validate_matches_the_cli(tmp_path):
    cs = tangent.ConstraintSet.load(FR3_TABLETOP)
    ws = cs.workspace
    ws.max_m = [-1, 0.9, 1.4]
    cs.workspace = ws
    path = tmp_path / "bad.yaml"
    path.write_text(cs.to_yaml())
    cli = subprocess.run([TANGENT_BIN, "validate", str(path)], capture_output=True, text=True)
    assert cli.returncode != 0
    mine = cs.validate()
    assert mine and all(line.split(": ", 1)[1] in cli.stdout + cli.stderr for line in mine)


# ---- Filter

def test_filter_from_paths_and_from_objects_agree():
    a = tangent.Filter(FR3, FR3_TABLETOP, config=FR3_FILTER)
    robot = tangent.RobotModel(FR3)
    b = tangent.Filter(robot, tangent.ConstraintSet.load(FR3_TABLETOP), config=FR3_FILTER)
    assert a.rows == b.rows and a.row_names == b.row_names and a.rate_hz == 60
    rng = np.random.default_rng(3)
    q = np.array(FR3_Q0)
    for _ in range(50):
        dq_policy = rng.normal(0, 0.5, 7)
        dq_a, sa = a.step(q, dq_policy)
        dq_b, sb = b.step(q, dq_policy)
        np.testing.assert_array_equal(dq_a, dq_b)
        assert sa.status == sb.status and sa.k_max == sb.k_max
        q = q + a.dt_s * dq_a
    assert len(a.row_types) == a.rows and set(a.row_types) >= {"joint_limit", "plane", "box", "workspace"}
    assert a.describe(a.row_types.index("plane")).startswith("plane table")
    with pytest.raises(IndexError):
        a.describe(a.rows)


def test_filter_keeps_the_hand_off_the_table(fr3_filter):
    # straight down: joint velocities that lower the hand into the table (data/replay/fr3_into_table.csv)
    q = np.array(FR3_Q0)
    dq_policy = np.array([0, 0.6, 0, -0.5, 0, 0.4, 0])
    worst_safe, worst_unsafe, q_unsafe = -1.0, -1.0, q.copy()
    for _ in range(360):
        dq, s = fr3_filter.step(q, dq_policy)
        assert np.all(np.isfinite(dq))
        q = q + fr3_filter.dt_s * dq
        q_unsafe = q_unsafe + fr3_filter.dt_s * dq_policy
        worst_safe = max(worst_safe, fr3_filter.evaluate(q)[0].max())
        worst_unsafe = max(worst_unsafe, fr3_filter.evaluate(q_unsafe)[0].max())
    assert worst_unsafe > 0.05  # the policy alone drives deep into the table
    assert worst_safe <= 1e-4
    assert s.touching > 0 and len(s.touching_rows) == min(s.touching, 16)
    assert s.touching_k == sorted(s.touching_k, reverse=True)
    assert any(fr3_filter.describe(r).startswith("plane table") for r in s.touching_rows)
    np.testing.assert_array_equal(fr3_filter.k, fr3_filter.k)  # the last step's values are readable
    assert len(fr3_filter.all_touching_rows) == s.touching


def test_filter_evaluate_jacobian_against_finite_differences(fr3_filter):
    q = np.array(FR3_Q0)
    k, J, psi = fr3_filter.evaluate(q)
    assert k.shape == (fr3_filter.rows,) and J.shape == (fr3_filter.rows, 7) and np.all(psi == 0)
    h = 1e-6
    for j in range(7):
        e = np.zeros(7)
        e[j] = h
        fd = (fr3_filter.evaluate(q + e)[0] - fr3_filter.evaluate(q - e)[0]) / (2 * h)
        np.testing.assert_allclose(J[:, j], fd, atol=1e-5)


def test_stale_inputs_brake_and_say_which(fr3_filter):
    q = np.array(FR3_Q0)
    dq_policy = np.full(7, 0.3)
    _, fresh = fr3_filter.step(q, dq_policy, now=10.0, action_time=10.0, state_time=10.0)
    assert fresh.status != tangent.FilterStatus.stale and fresh.stale_inputs == 0
    dq, s = fr3_filter.step(q, dq_policy, now=10.5, action_time=10.0)
    assert s.status == tangent.FilterStatus.stale and s.stale_reasons == ["action"] and s.stale_inputs == 1
    assert np.linalg.norm(dq) < np.linalg.norm(dq_policy)
    _, s = fr3_filter.step(q, dq_policy, now=11.0, state_time=12.0)  # a state from the future
    assert s.stale_reasons == ["state"]
    dq, s = fr3_filter.reject()
    assert s.status == tangent.FilterStatus.invalid and np.all(dq == 0)


def test_bad_filter_config_names_file_and_key(tmp_path):
    cfg = tmp_path / "f.yaml"
    cfg.write_text(open(FR3_FILTER).read().replace("tau: 1.0e-3", "tau: 2"))
    with pytest.raises(tangent.Error, match="tau"):
        tangent.Filter(FR3, FR3_TABLETOP, config=str(cfg))
    with pytest.raises(tangent.Error, match="no sphere cover"):
        tangent.Filter(tangent.RobotModel(data("robots", "fr3", "fr3.urdf"), tip_link="fr3_hand"), FR3_TABLETOP)
    with pytest.raises(ValueError, match="rate_hz"):
        tangent.Filter(FR3, FR3_TABLETOP, rate_hz=-1)


def test_live_snapshots_move_the_boxes():
    f = tangent.Filter(FR3, FR3_TABLETOP, config=FR3_FILTER, live_boxes=2)
    assert f.live_capacity == 2
    q = np.array(FR3_Q0)
    hand = tangent.RobotModel(FR3).fk(q, "fr3_hand")[:3, 3]
    _, before = f.step(q, np.zeros(7), now=1.0)
    assert before.status == tangent.FilterStatus.stale and "perception" in before.stale_reasons  # no snapshot yet
    f.set_snapshot(1.0, [tangent.Box("cup", hand + [0.0, 0.0, -0.16], [0.08, 0.08, 0.08], id=7)])
    dq, s = f.step(q, np.array([0, 0.6, 0, -0.5, 0, 0.4, 0]), now=1.01)
    assert s.status != tangent.FilterStatus.stale and s.perception_age_s == pytest.approx(0.01)
    assert any("cup" in f.describe(r) for r in s.touching_rows) or s.k_max > -0.2
    with pytest.raises(tangent.Error, match="3 boxes for 2 slots"):
        f.set_snapshot(1.02, [tangent.Box("x", [0, 0, 0], [0.1, 0.1, 0.1])] * 3)
    _, s = f.step(q, np.zeros(7), now=1.03)
    assert s.perception_age_s == pytest.approx(0.03)  # the refused snapshot changed nothing
    with pytest.raises(tangent.Error, match="no live box slots"):
        tangent.Filter(FR3, FR3_TABLETOP).set_snapshot(0.0, [])


# ---- PolicyRunner and CartesianPolicy

def test_policy_runner_executes_the_chunk_rows_in_order(fr3_filter):
    runner = tangent.PolicyRunner(fr3_filter, policy_rate_hz=15, chunk_size=10, execute=8)
    chunk = np.zeros((10, 7))
    chunk[:, 0] = np.arange(10) * 0.01  # row i: joint 1 at 0.01 i rad/s
    assert runner.submit(0.0, chunk) == tangent.SubmitResult.accepted
    q = np.array(FR3_Q0)
    for step in range(40):
        t = step / 60
        dq, r = runner.step(q, t)
        i = min(int(np.floor(t * 15 + 1e-9)), 7)
        assert r.action == i and r.chunk == 0
        np.testing.assert_allclose(runner.action, chunk[i])
        assert r.window_ended == (t >= 8 / 15 - 1e-12)
    assert runner.submit(-1.0, chunk) == tangent.SubmitResult.out_of_order
    with pytest.raises(ValueError, match=r"actions: expected shape \(N, 7\), got \(10, 6\)"):
        runner.submit(1.0, np.zeros((10, 6)))
    with pytest.raises(ValueError, match="11 rows; a chunk holds 1 to 10"):
        runner.submit(1.0, np.zeros((11, 7)))
    with pytest.raises(ValueError, match="not C-contiguous"):
        runner.submit(1.0, np.zeros((7, 10)).T)
    with pytest.raises(ValueError, match="NaN"):
        runner.submit(1.0, np.full((2, 7), np.nan))
    with pytest.raises(ValueError, match="interpolation"):
        tangent.PolicyRunner(fr3_filter, interpolation="cubic")
    with pytest.raises(ValueError):
        tangent.PolicyRunner(fr3_filter, chunk_size=4, execute=8)


def test_policy_runner_keeps_its_filter_alive():
    runner = tangent.PolicyRunner(tangent.Filter(FR3, FR3_TABLETOP, config=FR3_FILTER))
    gc.collect()
    runner.submit(0.0, np.zeros((3, 7)))
    dq, r = runner.step(np.array(FR3_Q0), 0.0)
    assert r.filter.status == tangent.FilterStatus.ok and np.all(dq == 0)


def test_cartesian_policy_tracks_the_commanded_velocity():
    robot = tangent.RobotModel(IIWA)
    c = tangent.CartesianPolicy(robot, damping_m=1e-4)
    assert c.dim == 2 and c.dof == 7
    q = np.array(IIWA_Q0)
    v = np.array([0.3, -0.2])
    dq = c.map(q, v)
    np.testing.assert_allclose(c.jacobian @ dq, v, atol=1e-4)
    h = 1e-6
    np.testing.assert_allclose((c.position(q + h * dq) - c.position(q - h * dq)) / (2 * h), v, atol=1e-4)
    with pytest.raises(ValueError, match="v: expected 2 entries, got 3"):
        c.map(q, np.zeros(3))
    with pytest.raises(ValueError):
        tangent.CartesianPolicy(robot, link="nope")
    f = tangent.Filter(IIWA, AIR_HOCKEY, config=IIWA_FILTER)
    runner = tangent.PolicyRunner(f, policy_rate_hz=12.5, chunk_size=16, execute=16, cartesian=c)
    assert runner.action_dim == 2
    runner.submit(0.0, np.tile(v, (16, 1)))
    _, r = runner.step(q, 0.0)
    np.testing.assert_allclose(runner.action, v)
    np.testing.assert_allclose(runner.joint_action, dq)


# ---- cameras, the scene pipeline, hand-eye

def test_camera_files_and_projection(tmp_path):
    cam = tangent.Camera.load(data("samples", "camera.yaml"))
    assert (cam.name, cam.width, cam.height, cam.distortion_model) == ("wrist", 640, 480, "plumb_bob")
    p = np.array([0.05, -0.03, 0.6])
    uv = cam.project(p)
    np.testing.assert_allclose(cam.unproject(uv, 0.6), p, atol=1e-9)
    assert cam.project([0, 0, -1.0]) is None
    for fmt in ("tangent", "opencv", "ros"):
        path = tmp_path / f"{fmt}.yaml"
        path.write_text(cam.to_yaml(fmt))
        again = tangent.Camera.load(str(path))
        np.testing.assert_allclose(again.K, cam.K)
        np.testing.assert_allclose(again.distortion, cam.distortion)
    with pytest.raises(tangent.Error, match="focal"):
        tangent.Camera("c", 64, 48, np.diag([0.0, 50.0, 1.0]))
    with pytest.raises(ValueError, match="distortion_model"):
        tangent.Camera("c", 64, 48, np.diag([50.0, 50.0, 1.0]), distortion_model="kb")


def test_run_scene_writes_what_the_cli_writes(tmp_path):
    scene = data("scenes", "tabletop_small")
    out = tmp_path / "cli.yaml"
    subprocess.run([TANGENT_BIN, "scene", scene, "-o", str(out), "-q"], check=True)
    result = tangent.run_scene(scene)
    def strip(text):
        return [l for l in text.splitlines() if not l.startswith(("created:", "  tool:", "  scene:"))]
    assert strip(result.constraints.to_yaml()) == strip(out.read_text())
    names = {o["name"] for o in result.objects}
    assert names == {b.name for b in result.constraints.boxes} and "apple" not in names  # a target: no box
    assert result.table is not None and result.table_inliers > 1000
    assert set(result.clouds) >= {1, 2, 3, 4} and all(c.shape[1] == 3 for c in result.clouds.values())
    assert "box" in result.summary()
    files = result.write_report(str(tmp_path / "report"))
    assert os.path.exists(files["cloud_ply"]) and len(files["overlays"]) == 2
    opts = tangent.PipelineOptions()
    opts.voxel_m = -1
    assert opts.check() and "voxel_m" in opts.check()[0]
    with pytest.raises(tangent.Error, match="voxel_m"):
        tangent.run_scene(scene, options=opts)
    with pytest.raises(tangent.Error, match="scene.yaml"):
        tangent.run_scene(str(tmp_path))


def _render(camera, boxes, table_z=0.0):
    """Depth (metres) and instance ids of axis-aligned boxes on a table z = table_z, by ray casting."""
    v, u = np.mgrid[0:camera.height, 0:camera.width]
    K = camera.K
    rays_c = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u, float)], -1)
    T = camera.T_base_camera
    d = rays_c @ T[:3, :3].T  # ray directions in the base frame for unit camera depth
    o = T[:3, 3]
    s = np.full(u.shape, np.inf)  # camera depth of the nearest hit (z_camera = s)
    ids = np.zeros(u.shape, np.uint16)
    with np.errstate(divide="ignore", invalid="ignore"):
        s_table = (table_z - o[2]) / d[..., 2]
        s = np.where(s_table > 0, s_table, np.inf)
        for i, (lo, hi) in enumerate(boxes, start=1):
            t0 = (np.asarray(lo) - o) / d
            t1 = (np.asarray(hi) - o) / d
            near = np.minimum(t0, t1).max(-1)
            far = np.maximum(t0, t1).min(-1)
            hit = (near <= far) & (near > 0) & (near < s)
            s = np.where(hit, near, s)
            ids[hit] = i
    depth = np.where(np.isfinite(s), s, 0.0).astype(np.float32)
    return depth, ids


def _look_at(eye, target):
    z = np.asarray(target, float) - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, [0, 0, 1.0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    T = np.eye(4)
    T[:3, :3] = np.stack([x, y, z], 1)
    T[:3, 3] = eye
    return T


def test_run_pipeline_on_numpy_images_recovers_the_boxes():
    K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
    cams = [tangent.Camera(name, 640, 480, K, _look_at(np.array(eye), [0.5, 0.0, 0.05]))
            for name, eye in (("a", [0.5, -0.7, 0.6]), ("b", [1.1, 0.4, 0.7]), ("c", [-0.1, 0.4, 0.8]))]
    boxes = [([0.40, -0.10, 0.0], [0.52, 0.00, 0.15]), ([0.55, 0.05, 0.0], [0.65, 0.20, 0.08])]
    depths, masks = zip(*(_render(c, boxes) for c in cams))
    depths_mm = [np.round(d * 1000).astype(np.uint16) for d in depths]
    objects = [tangent.SceneObject(1, "tall"), tangent.SceneObject(2, "flat", margin_m=0.0)]
    opts = tangent.PipelineOptions()
    opts.clearance_m = 0.0
    for images in (depths, depths_mm):
        result = tangent.run_pipeline(cams, list(images), list(masks), objects, options=opts)
        by_name = {b.name: b for b in result.constraints.boxes}
        assert set(by_name) == {"tall", "flat"}
        for (lo, hi), name in zip(boxes, ("tall", "flat")):
            b = by_name[name]
            # a box holds its object: the true corners are inside, and it is at most a few mm larger
            corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
            local = (corners - b.center_m) @ b.R_base_box
            assert np.all(np.abs(local) <= b.size_m / 2 + 2e-3), name
            assert np.prod(b.size_m) <= np.prod(np.subtract(hi, lo)) * 1.25, name
        assert result.table is not None and abs(result.table.offset_m) < 3e-3
    with pytest.raises(ValueError, match=r"depths\[1\]: expected shape \(480, 640\)"):
        tangent.run_pipeline(cams, [depths[0], depths[1][:10], depths[2]], list(masks))
    with pytest.raises(TypeError, match=r"masks\[0\]: expected an integer id image"):
        tangent.run_pipeline(cams, list(depths), [m.astype(np.float32) for m in masks])
    with pytest.raises(tangent.Error, match="3 cameras need as many"):
        tangent.run_pipeline(cams, list(depths[:2]), list(masks))


def _pose(rng):
    from math import cos, sin
    a, b, c = rng.uniform(-0.8, 0.8, 3)
    Rx = np.array([[1, 0, 0], [0, cos(a), -sin(a)], [0, sin(a), cos(a)]])
    Ry = np.array([[cos(b), 0, sin(b)], [0, 1, 0], [-sin(b), 0, cos(b)]])
    Rz = np.array([[cos(c), -sin(c), 0], [sin(c), cos(c), 0], [0, 0, 1]])
    T = np.eye(4)
    T[:3, :3] = Rz @ Ry @ Rx
    T[:3, 3] = rng.uniform(-0.3, 0.3, 3) + [0.5, 0, 0.4]
    return T


def test_hand_eye_recovers_the_camera_mount():
    rng = np.random.default_rng(11)
    X = _pose(rng)  # T_gripper_camera
    X[:3, 3] = [0.03, -0.02, 0.08]
    T_base_board = _pose(rng)
    grippers = np.array([_pose(rng) for _ in range(8)])
    boards = np.array([np.linalg.inv(X) @ np.linalg.inv(G) @ T_base_board for G in grippers])
    for method in ("park", "tsai", "shah"):
        r = tangent.solve_hand_eye(grippers, boards, method=method)
        np.testing.assert_allclose(r.X, X, atol=1e-6)
        np.testing.assert_allclose(r.Y, T_base_board, atol=1e-6)
        assert r.method == method and r.max_translation_mm < 1e-3
    with pytest.raises(tangent.Error, match="axes|axis|rotation"):
        same_axis = grippers.copy()
        for G in same_axis:
            G[:3, :3] = np.eye(3)
        tangent.solve_hand_eye(same_axis, boards)
    with pytest.raises(ValueError, match="pair up"):
        tangent.solve_hand_eye(grippers, boards[:5])
    with pytest.raises(ValueError, match="method"):
        tangent.solve_hand_eye(grippers, boards, method="magic")


def test_every_remaining_property_reads_what_the_files_say(fr3_filter, fr3):
    # Filter: G from the URDF limits (velocity_scale 1), the preset's deceleration and staleness
    np.testing.assert_allclose(fr3_filter.v_max, fr3.velocity_limits)
    np.testing.assert_allclose(fr3_filter.a_max, np.full(7, 10.0))
    assert fr3_filter.stale_after_s == 0.1
    q = np.array(FR3_Q0)
    dq, s = fr3_filter.step(q, np.full(7, 0.2))
    assert fr3_filter.unscaled_velocity.shape == (7,)
    if s.scale < 1:
        assert np.linalg.norm(dq) < np.linalg.norm(fr3_filter.unscaled_velocity)
    assert fr3_filter.robot.name == "fr3" and fr3_filter.robot.spheres.sphere_count == fr3.spheres.sphere_count
    assert "Filter fr3" in repr(fr3_filter)
    # RobotModel
    assert fr3.urdf_path.endswith("fr3.urdf") and fr3.base_link == fr3.link_names[0]
    assert fr3.tip_link in fr3.link_names and isinstance(fr3.warnings, list)
    # a cover's source and stats from its file
    assert fr3.spheres.source_urdf and fr3.spheres.tolerance_m > 0 and fr3.spheres.robot == "fr3"
    assert {st["link"] for st in fr3.spheres.stats} <= {l.link for l in fr3.spheres.links}
    # a perceived box carries how it was made
    result = tangent.run_scene(data("scenes", "tabletop_small"))
    box = next(b for b in result.constraints.boxes if b.name == "box")
    assert box.points > 100 and box.views == 2 and box.source.method in ("points", "points+silhouette", "hull")
    assert box.source.views == ["left", "right"] and 0 < box.source.consistent_depth_share <= box.source.valid_depth_share <= 1
    assert box.source.conservative is False and np.all(box.velocity_mps == 0) and np.all(box.angular_velocity_radps == 0)
    cs = result.constraints
    assert cs.source_scene.endswith("tabletop_small") and cs.frame == "base" and cs.created == ""
    assert result.camera_names == ["left", "right"] and all(isinstance(w, str) for w in result.warnings)
    assert set(result.times_ms) == {"lift", "consistency", "fuse", "clean", "plane", "boxes", "hull", "silhouette"}
    # options as `tangent scene` defaults them
    o = tangent.PipelineOptions()
    assert (o.erode_px, o.object_stride_px, o.voxel_m, o.threads) == (1, 1, 0.004, 0) and o.check() == []
    assert o.table is None and o.workspace is None and o.clearance_m == 0.02
    o.table = tangent.Plane("table", [0, 0, 1], 0.0)
    known = tangent.run_scene(data("scenes", "tabletop_small"), options=o)
    assert known.table.offset_m == 0.0 and known.table_inliers == 0
    obj = tangent.SceneObject(3, "can", tangent.ObjectRole.target, 0.01)
    assert (obj.id, obj.name, obj.role, obj.margin_m) == (3, "can", tangent.ObjectRole.target, 0.01)
    with pytest.raises(ValueError, match="id"):
        tangent.SceneObject(0, "background")
