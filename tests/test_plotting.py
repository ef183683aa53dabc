"""Pictures and exports of a run folder through the command line (issue 11): ``sphfw plot``,
``sphfw plot --diagnostics``, ``sphfw animate`` and ``sphfw export --vtk``, on one tiny dam
break made once for the module. The VTK files are read back with VTK's own XML reader, an
independent check of the format, against the snapshots as h5py reads them."""
from __future__ import annotations

import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import matplotlib.image as mpimg
import numpy as np
import pytest
from click.testing import CliRunner
from conftest import CONFIGS
from PIL import Image
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

import sphfw
import sphfw.plotting
from sphfw.cli import main
from sphfw.config import load_config

OUTPUTS = 4  # t = 0, 0.1, 0.2, 0.3


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The demo dam break at dx = 0.1 (200 fluid and 318 wall particles) to t = 0.3 s, a snapshot
    every 0.1 s: four snapshots, a few seconds."""
    cfg = load_config(CONFIGS / "dam_break_2d.yaml",
                      ["scene.dx=0.1", "run.t_end=0.3", "output.every=0.1", "run.progress=false"])
    out = sphfw.run(cfg, tmp_path_factory.mktemp("plotting") / "run").outdir
    assert len(list((out / "snapshots").glob("snap_*.h5"))) == OUTPUTS
    return out


def invoke(*args: object):  # type: ignore[no-untyped-def]
    result = CliRunner().invoke(main, [str(a) for a in args])
    assert "Traceback" not in result.output, result.output
    return result


def ok(*args: object) -> str:
    """Run a command that must succeed; return its one line of stderr."""
    result = invoke(*args)
    assert result.exit_code == 0, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1, result.output
    return lines[0]


def colours(path: Path) -> int:
    image = mpimg.imread(path)
    return len(np.unique(image.reshape(-1, image.shape[-1]), axis=0))


def test_plot_writes_a_picture_of_the_field(run_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "fig.png"
    line = ok("plot", run_dir, "--field", "p", "--time", 0.2, "-o", out, "--dpi", 100)
    assert str(out) in line
    image = mpimg.imread(out)
    assert image.shape[1] == 800  # 8 inches at 100 dpi; the height follows the tank's aspect
    assert 0.5 * 800 < image.shape[0] < 800, image.shape
    assert colours(out) > 50  # a colour map, not a blank or single-colour figure
    # the API fixes the size when asked, and the default name carries the field and the time
    sized = sphfw.plotting.plot_field(run_dir, "v", 0.1, tmp_path / "v.png", figsize=(6.0, 4.0), dpi=50)
    assert mpimg.imread(sized).shape[:2] == (200, 300)
    line = ok("plot", run_dir)
    assert (run_dir / "plot_p_0.3.png").exists() and "plot_p_0.3.png" in line


def test_plot_shows_the_snapshot_nearest_the_time(run_dir: Path) -> None:
    """The time stamp is the nearest snapshot's, and each field gets its name and unit."""
    frame = sphfw.plotting._frame(sorted((run_dir / "snapshots").glob("*.h5"))[1], "v")
    assert frame.time == pytest.approx(0.1) and np.all(frame.values >= 0)
    assert sphfw.plotting.time_stamp(0.5) == "t = 0.500 s"
    assert sphfw.plotting.field_label("p", 2) == "pressure p (Pa)"
    assert sphfw.plotting.field_label("v", 2) == "speed |v| (m/s)"
    assert sphfw.plotting.field_label("rho", 2) == "density rho (kg/m^3)"
    assert sphfw.plotting._pick(sorted((run_dir / "snapshots").glob("*.h5")), 0.13) == 1


def test_plot_diagnostics(run_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "diag.png"
    line = ok("plot", run_dir, "--diagnostics", "-o", out)
    assert str(out) in line and colours(out) > 10


def test_animate_gif_has_a_frame_per_snapshot(run_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "run.gif"
    line = ok("animate", run_dir, "--field", "v", "-o", out, "--fps", 5, "--dpi", 40)
    assert str(out) in line
    with Image.open(out) as gif:
        assert gif.n_frames == OUTPUTS


def test_animate_mp4(run_dir: Path, tmp_path: Path) -> None:
    if not sphfw.plotting.mp4_encoder():
        pytest.skip("no ffmpeg on PATH and imageio-ffmpeg not installed")
    out = tmp_path / "run.mp4"
    ok("animate", run_dir, "-o", out, "--dpi", 40)
    assert out.read_bytes()[4:8] == b"ftyp"  # an MP4 container
    try:
        import imageio_ffmpeg
    except ImportError:  # a system ffmpeg wrote it; nothing here to count its frames with
        return
    assert imageio_ffmpeg.count_frames_and_secs(str(out))[0] == OUTPUTS


def test_animate_mp4_without_an_encoder_writes_a_gif(run_dir: Path, tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(sphfw.plotting, "mp4_encoder", lambda: False)
    result = invoke("animate", run_dir, "-o", tmp_path / "run.mp4", "--dpi", 40)
    assert result.exit_code == 0, result.output
    assert "no mp4 encoder" in result.output and "run.gif" in result.output
    assert not (tmp_path / "run.mp4").exists()
    with Image.open(tmp_path / "run.gif") as gif:
        assert gif.n_frames == OUTPUTS


def test_vtk_export_reads_back_with_vtk(run_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "vtk"
    line = ok("export", run_dir, "--vtk", "-o", out)
    assert "particles.pvd" in line
    snapshots = sorted((run_dir / "snapshots").glob("snap_*.h5"))
    collection = ET.parse(out / "particles.pvd").getroot()
    entries = collection.findall("./Collection/DataSet")
    assert len(entries) == len(snapshots) == OUTPUTS
    reader = vtkXMLPolyDataReader()
    for entry, path in zip(entries, snapshots):
        reader.SetFileName(str(out / entry.get("file")))
        reader.Update()
        poly = reader.GetOutput()
        with h5py.File(path, "r") as fh:
            assert float(entry.get("timestep")) == fh.attrs["time"]
            x = fh["x"][()]
            assert poly.GetNumberOfPoints() == len(x) and poly.GetNumberOfVerts() == len(x)
            points = vtk_to_numpy(poly.GetPoints().GetData())
            assert np.array_equal(points[:, :2], x) and np.all(points[:, 2] == 0.0)
            point_data = poly.GetPointData()
            names = {point_data.GetArrayName(k) for k in range(point_data.GetNumberOfArrays())}
            assert names == set(fh) - {"x"}
            assert np.array_equal(vtk_to_numpy(point_data.GetArray("p")), fh["p"][()])
            velocity = vtk_to_numpy(point_data.GetArray("v"))
            assert np.array_equal(velocity[:, :2], fh["v"][()]) and np.all(velocity[:, 2] == 0.0)
            assert np.array_equal(vtk_to_numpy(point_data.GetArray("kind")), fh["kind"][()])
            assert vtk_to_numpy(poly.GetFieldData().GetArray("TimeValue"))[0] == fh.attrs["time"]
    ok("export", run_dir, "--vtk")  # the default folder
    assert (run_dir / "vtk" / "particles.pvd").exists()
    assert len(list((run_dir / "vtk").glob("snap_*.vtp"))) == OUTPUTS


@pytest.mark.parametrize("args, words", [
    (["plot", "{empty}"], ["not a sphfw run folder"]),
    (["plot", "{missing}"], ["no such run folder"]),
    (["plot", "{run}", "--field", "pressure"], ["unknown field 'pressure'", "available: p, rho, v"]),
    (["plot", "{run}", "--time", "5"], ["outside the run", "0 to 0.3 s"]),
    (["plot", "{run}", "--time", "-1"], ["outside the run"]),
    (["plot", "{run}", "-o", "{tmp}/fig.bmp"], ["unknown output extension (.bmp)", ".png"]),
    (["plot", "{empty}", "--diagnostics"], ["no diagnostics.nc"]),
    (["animate", "{run}", "-o", "{tmp}/run.avi"], ["unknown output extension (.avi)", ".mp4 or .gif"]),
    (["animate", "{run}", "--field", "q", "-o", "{tmp}/a.gif"], ["unknown field 'q'"]),
    (["export", "{empty}", "--vtk"], ["not a sphfw run folder"]),
    (["export", "{run}"], ["--vtk"]),
])
def test_bad_input_exits_2_with_a_message(run_dir: Path, tmp_path: Path, args: list[str], words: list[str]) -> None:
    (tmp_path / "empty").mkdir()
    where = {"run": run_dir, "empty": tmp_path / "empty", "missing": tmp_path / "nowhere", "tmp": tmp_path}
    result = invoke(*[a.format(**where) for a in args])
    assert result.exit_code == 2, result.output
    assert result.output.startswith("sphfw: error: ") and len(result.output.strip().splitlines()) == 1
    for word in words:
        assert word in result.output, (word, result.output)


def test_without_matplotlib_plot_says_what_to_install(run_dir: Path, tmp_path: Path,
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib raises ImportError
    result = invoke("plot", run_dir, "-o", tmp_path / "fig.png")
    assert result.exit_code == 1 and "install sphfw[plot]" in result.output, result.output
    assert not (tmp_path / "fig.png").exists()
