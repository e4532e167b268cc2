"""The ``teapot``, ``tessellate`` and ``convert`` commands, run in-process in tmp_path.

The files are read back with trimesh (an independent reader) and compared with the printed
counts and with the library's own tessellation; the triangle count has a closed form: 32
patches of 2 n^2 triangles, less the n degenerate ones along each of the 8 collapsed patch
edges (lid top, bottom centre) that welding removes. Every user error gives exit status 2
and exactly one line on stderr.
"""

from __future__ import annotations

import importlib.util
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

from casteljau import BezierCurve, circle
from casteljau.cli import _progress, main
from casteljau.datasets import teapot
from casteljau.io.bpt import read_bpt, write_bpt
from casteljau.io.export import find_writer, read
from casteljau.surfaces import sphere
from casteljau.tessellate import tessellate_curve, tessellate_surface

COUNTS = re.compile(r"(\d+) patches, (\d+) vertices, (\d+) triangles")


def available(module: str) -> bool:
    try:
        return importlib.util.find_spec(module) is not None
    except ModuleNotFoundError:
        return False


def one_error_line(capsys) -> str:
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith("casteljau: error: ")
    return lines[0]


def load(path: Path) -> trimesh.Trimesh:
    loaded = trimesh.load(str(path), process=False)
    if isinstance(loaded, trimesh.Scene):
        (loaded,) = loaded.geometry.values()
    return loaded


def triangles(n: int) -> int:
    return 32 * 2 * n * n - 8 * n


# ----------------------------------------------------------------------------- teapot
@pytest.mark.parametrize("n", [None, 4])
def test_teapot_writes_glb_and_obj_with_the_printed_counts(tmp_path, capsys, n):
    out = tmp_path / "out" / "deeper"
    argv = ["teapot", "--out", str(out)] + ([] if n is None else ["--resolution", str(n)])
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    patches, vertices, faces = map(int, COUNTS.search(captured.out).groups())
    resolution = 16 if n is None else n
    assert patches == 32 and faces == triangles(resolution)
    assert re.search(r"tessellated in \d+\.\d+ s", captured.out)
    expected = tessellate_surface(teapot(), resolution).weld(0.0)
    assert vertices == expected.vertex_count
    obj = load(out / "teapot.obj")
    np.testing.assert_array_equal(obj.vertices, expected.vertices)  # OBJ is lossless
    np.testing.assert_array_equal(obj.faces, expected.faces)
    glb = load(out / "teapot.glb")
    assert glb.vertices.shape == (vertices, 3) and glb.faces.shape == (faces, 3)
    np.testing.assert_array_equal(glb.vertices, expected.vertices.astype(np.float32))
    import casteljau.render

    expected_files = ["teapot.glb", "teapot.obj"]
    if casteljau.render.available():
        expected_files.append("teapot.png")
    assert sorted(p.name for p in out.iterdir()) == expected_files


def test_teapot_defaults_to_the_current_folder(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["teapot", "--resolution", "2"]) == 0
    assert "teapot.glb" in capsys.readouterr().out
    assert (tmp_path / "teapot.glb").is_file() and (tmp_path / "teapot.obj").is_file()


def test_teapot_tolerance(tmp_path, capsys):
    status = main(["teapot", "--out", str(tmp_path), "--tolerance", "0.01"])
    if available("casteljau.tessellate.adaptive"):
        assert status == 0
        assert COUNTS.search(capsys.readouterr().out)
        assert load(tmp_path / "teapot.obj").faces.shape[0] > 0
    else:
        assert status == 2
        line = one_error_line(capsys)
        assert "--tolerance" in line and "tessellate_adaptive" in line
        assert "not available" in line


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--resolution", "0"], "--resolution"),
        (["--resolution", "x"], "--resolution"),
        (["--tolerance", "-1"], "--tolerance"),
        (["--tolerance", "nan"], "--tolerance"),
        (["--resolution", "4", "--tolerance", "0.1"], "not allowed with"),
    ],
)
def test_teapot_bad_arguments(tmp_path, capsys, argv, needle):
    assert main(["teapot", "--out", str(tmp_path), *argv]) == 2
    assert needle in one_error_line(capsys)


def test_teapot_out_must_be_a_folder(tmp_path, capsys):
    target = tmp_path / "file"
    target.write_text("x")
    assert main(["teapot", "--out", str(target)]) == 2
    assert "not a folder" in one_error_line(capsys)


def test_python_dash_m_teapot(tmp_path):
    done = subprocess.run(
        [sys.executable, "-m", "casteljau", "teapot", "--resolution", "2", "--out",
         str(tmp_path)],
        capture_output=True, text=True, timeout=120, check=False,
    )
    assert done.returncode == 0, done.stderr
    assert COUNTS.search(done.stdout).group(3) == str(triangles(2))


# ----------------------------------------------------------------------------- tessellate
@pytest.mark.parametrize(("name", "count"), [("teapot", 32), ("teapot:lid", 8),
                                             ("teapot:spout", 4)])
def test_tessellate_data_sets(tmp_path, capsys, name, count):
    out = tmp_path / "mesh.stl"
    assert main(["tessellate", name, "--out", str(out), "--resolution", "3"]) == 0
    patches, vertices, faces = map(int, COUNTS.search(capsys.readouterr().out).groups())
    assert patches == count
    assert load(out).faces.shape == (faces, 3)
    part = None if name == "teapot" else name.split(":")[1]
    assert faces == tessellate_surface(teapot(part), 3).weld(0.0).face_count


def test_tessellate_bpt_and_surface_documents(tmp_path, capsys):
    pot = tmp_path / "pot.bpt"
    write_bpt(teapot(), pot)
    out = tmp_path / "pot.ply"
    assert main(["tessellate", str(pot), "--out", str(out)]) == 0
    assert int(COUNTS.search(capsys.readouterr().out).group(3)) == triangles(16)
    doc = tmp_path / "sphere.json"
    doc.write_text(json.dumps(sphere([0.0, 0.0, 0.0], 1.0).to_dict()))
    glb = tmp_path / "sphere.glb"
    assert main(["tessellate", str(doc), "--out", str(glb), "--resolution", "6"]) == 0
    capsys.readouterr()
    mesh = load(glb)
    np.testing.assert_allclose(np.linalg.norm(mesh.vertices, axis=1), 1.0, rtol=1e-7)
    assert trimesh.Trimesh(mesh.vertices, mesh.faces).is_watertight


def test_tessellate_curve_documents_to_polylines(tmp_path, capsys):
    curves = [BezierCurve([[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]]), circle([0.0, 0.0], 1.0)]
    doc = tmp_path / "curves.json"
    doc.write_text(json.dumps([c.to_dict() for c in curves]))
    out = tmp_path / "lines.json"
    assert main(["tessellate", str(doc), "--out", str(out), "--resolution", "8"]) == 0
    assert "2 curves, 18 points" in capsys.readouterr().out
    lines = read(out, "polylines")
    for line, curve in zip(lines, curves, strict=True):
        assert line == tessellate_curve(curve, 9)
    svg = tmp_path / "lines.svg"
    assert main(["tessellate", str(doc), "--out", str(svg)]) == 0
    assert svg.read_text().count("<path") == 2


def test_tessellate_curves_to_tolerance(tmp_path, capsys):
    doc = tmp_path / "c.json"
    doc.write_text(json.dumps(circle([0.0, 0.0], 1.0).to_dict()))
    out = tmp_path / "c.obj"
    status = main(["tessellate", str(doc), "--out", str(out), "--tolerance", "1e-3"])
    if available("casteljau.tessellate.flatten"):
        assert status == 0, capsys.readouterr().err
        v = [ln.split()[1:3] for ln in out.read_text().splitlines() if ln.startswith("v ")]
        radius = np.linalg.norm(np.array(v, dtype=float), axis=1)
        assert np.all(radius <= 1.0 + 1e-12) and np.all(radius >= 1.0 - 1e-3 - 1e-12)
    else:
        assert status == 2 and "flatten" in one_error_line(capsys)


def test_tessellate_many_curves_to_tolerance(tmp_path, capsys):
    """All curves of the input in one flatten_curves call: the polylines of one flatten
    call per curve, in order; a tolerance one curve cannot meet names that curve."""
    from casteljau.tessellate import flatten

    curves = [
        BezierCurve([[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]]),
        circle([0.0, 0.0], 1.0),
        BezierCurve([[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 1.0], [1.0, 0.0, 1.0]]),
        BezierCurve([[5.0, 1.0], [6.0, 3.0], [7.0, 1.0]]),
    ]
    doc = tmp_path / "curves.json"
    doc.write_text(json.dumps([c.to_dict() for c in curves]))
    out = tmp_path / "lines.json"
    assert main(["tessellate", str(doc), "--out", str(out), "--tolerance", "1e-4"]) == 0
    lines = read(out, "polylines")
    assert len(lines) == len(curves)
    for line, curve in zip(lines, curves, strict=True):
        expected = flatten(curve, 1e-4)
        np.testing.assert_array_equal(line.points, expected.points)
    capsys.readouterr()
    big = [BezierCurve([[0.0, 0.0], [1.0, 1.0]]), BezierCurve([[0.0, 0.0], [1e15, 1.0]])]
    doc.write_text(json.dumps([c.to_dict() for c in big]))
    assert main(["tessellate", str(doc), "--out", str(out), "--tolerance", "1e-4"]) == 2
    assert "curves[1]" in one_error_line(capsys)


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["missing.json", "--out", "a.obj"], "no such file, nor a data set"),
        (["teapot", "--out", "a.xyz"], "--out for mesh must end in"),
        (["teapot", "--out", "a.glb", "--pixels", "2"], "go together"),
        (["teapot", "--out", "a.glb", "--pixels", "2", "--camera", "{oops"], "not valid JSON"),
        (["teapot", "--out", "a.glb", "--pixels", "2", "--camera", '{"view": 1}'], "view"),
        (["teapot", "--out", "a.glb", "--pixels", "2", "--camera", "nofile.json"],
         "cannot read"),
        (["teapot", "--out", "a.glb", "--pixels", "-1", "--camera", "{}"], "--pixels"),
        (["teapot", "--out", "a.glb", "--resolution", "2", "--pixels", "2", "--camera", "{}"],
         "cannot be combined"),
        (["teapot"], "--out"),
    ],
)
def test_tessellate_errors(tmp_path, monkeypatch, capsys, argv, needle):
    monkeypatch.chdir(tmp_path)
    assert main(["tessellate", *argv]) == 2
    assert needle in one_error_line(capsys)


def look_at(eye, target, up):
    """gluLookAt's matrix."""
    f = np.subtract(target, eye, dtype=float)
    f /= np.linalg.norm(f)
    side = np.cross(f, up)
    side /= np.linalg.norm(side)
    u = np.cross(side, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = side, u, -f
    m[:3, 3] = -m[:3, :3] @ np.asarray(eye, dtype=float)
    return m


def perspective(fov_y, aspect, near, far):
    """gluPerspective's matrix."""
    f = 1.0 / np.tan(np.radians(fov_y) / 2)
    return np.array([[f / aspect, 0, 0, 0], [0, f, 0, 0],
                     [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)],
                     [0, 0, -1, 0]])


def test_tessellate_with_a_camera(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    camera = {"view": look_at([8.0, -8.0, 6.0], [0.0, 0.0, 1.5], [0.0, 0.0, 1.0]).tolist(),
              "projection": perspective(40.0, 4 / 3, 1.0, 50.0).tolist(),
              "viewport": [0, 0, 640, 480]}
    status = main(["tessellate", "teapot", "--out", "a.glb", "--pixels", "1",
                   "--camera", json.dumps(camera)])
    if status == 2:  # until view-dependent adaptive tessellation exists
        line = one_error_line(capsys)
        assert "not available" in line and "tessellate_view" in line
    else:
        assert status == 0, capsys.readouterr().err
        assert COUNTS.search(capsys.readouterr().out)
        assert load(tmp_path / "a.glb").faces.shape[0] > 0


def test_tessellate_unreadable_inputs(tmp_path, capsys):
    for name, needle in (("x.svg", "casteljau.io.svg"), ("x.obj", "casteljau.io.obj"),
                         ("x.dat", "unknown input suffix")):
        path = tmp_path / name
        path.write_text("<svg/>" if name.endswith(".svg") else "v 0 0 0\n")
        status = main(["tessellate", str(path), "--out", str(tmp_path / "o.json")])
        if name != "x.dat" and available(needle):
            capsys.readouterr()  # the reader exists: whatever it makes of this file
            continue
        assert status == 2
        assert needle in one_error_line(capsys)
    folder = tmp_path / "folder.json"
    folder.mkdir()
    assert main(["tessellate", str(folder), "--out", "o.obj"]) == 2
    assert "folder" in one_error_line(capsys)
    bad = tmp_path / "bad.json"
    bad.write_text('{"type": "bezier"}')
    assert main(["tessellate", str(bad), "--out", str(tmp_path / "o.svg")]) == 2
    assert "control_points" in one_error_line(capsys)


# ----------------------------------------------------------------------------- convert
def test_convert_between_documents_and_bpt(tmp_path, capsys):
    bpt = tmp_path / "pot.bpt"
    assert main(["convert", "teapot", str(bpt)]) == 0
    assert "32" not in capsys.readouterr().err
    assert bpt.read_text() == write_bpt(teapot())
    doc = tmp_path / "pot.json"
    assert main(["convert", str(bpt), str(doc)]) == 0
    capsys.readouterr()
    surfaces = read(doc, "surfaces")
    assert len(surfaces) == 32
    np.testing.assert_array_equal([s.control_points for s in surfaces],
                                  read_bpt(bpt).control_points)
    curve = tmp_path / "c.json"
    curve.write_text(json.dumps(circle([1.0, 2.0], 3.0).to_dict()))
    again = tmp_path / "again.json"
    assert main(["convert", str(curve), str(again)]) == 0
    assert "1 curve;" in capsys.readouterr().out
    assert read(again, "curves") == [circle([1.0, 2.0], 3.0)]


def test_convert_to_svg_says_when_it_approximates(tmp_path, capsys):
    curve = tmp_path / "c.json"
    curve.write_text(json.dumps(circle([0.0, 0.0], 1.0).to_dict()))
    svg = tmp_path / "c.svg"
    assert main(["convert", str(curve), str(svg)]) == 0
    captured = capsys.readouterr()
    if find_writer("curves", ".svg").fallback:
        assert "approximately" in captured.err
    else:
        assert captured.err == ""
    assert "<path" in svg.read_text()
    assert main(["convert", str(curve), str(tmp_path / "c.xyz")]) == 2
    assert "OUT for curves must end in" in one_error_line(capsys)


# ----------------------------------------------------------------------------- progress
def test_progress_bar_only_on_a_terminal(monkeypatch):
    items = [1, 2, 3]
    assert _progress(items, "x") is items  # pytest's stderr is not a terminal
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True, raising=False)
    bar = _progress(items, "x")
    from tqdm import tqdm

    assert isinstance(bar, tqdm) and list(bar) == items
    assert _progress([1], "x") == [1]  # one part: no bar
