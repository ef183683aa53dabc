"""The XDMF 3 index a run writes read by independent readers, VTK's XDMF reader (ParaView's) and
meshio's ``TimeSeriesReader``: at every output time each gives the positions and every field of
the snapshot that h5py reads from the HDF5 file, value for value."""
from __future__ import annotations

from pathlib import Path

import h5py
import meshio
import numpy as np
import pytest
from conftest import small_tank
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline
from vtkmodules.vtkIOXdmf2 import vtkXdmfReader

import sphfw
from sphfw.config import resolve
from sphfw.io import write_snapshot, write_xdmf


def scene(dim: int):  # type: ignore[no-untyped-def]
    """A coarse tank to t = 0.06 s with an output every 0.02 s: four snapshots."""
    data = small_tank(dx=0.1)
    if dim == 3:
        data["scene"].update(gravity=[0.0, 0.0, -9.81], dimension=3,
                             fluid=[{"box": {"lower": [0.0, 0.0, 0.0], "upper": [0.3, 0.3, 0.3]}}],
                             walls=[{"inner": {"lower": [0.0, 0.0, 0.0], "upper": [0.3, 0.3, 0.45]}, "layers": 3}])
    data["run"]["t_end"], data["output"]["every"] = 0.06, 0.02
    return resolve(data, source="test")


@pytest.fixture(scope="module", params=[2, 3], ids=["2d", "3d"])
def run_dir(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, int]:
    """The folder of a small run in 2D and in 3D (each read by both readers), and its dimension."""
    return sphfw.run(scene(request.param), tmp_path_factory.mktemp("run"), progress=False).outdir, request.param


def test_vtk_reads_the_snapshots_h5py_reads(run_dir: tuple[Path, int]) -> None:
    out, dim = run_dir
    run = sphfw.open_run(out)
    reader = vtkXdmfReader()
    reader.SetFileName(str(out / "particles.xdmf"))
    reader.UpdateInformation()
    times = reader.GetOutputInformation(0).Get(vtkStreamingDemandDrivenPipeline.TIME_STEPS())
    assert times is not None and np.allclose(times, run.times)
    snapshots = sorted((out / "snapshots").glob("*.h5"))
    assert len(snapshots) == len(times) >= 3
    for time, path in zip(times, snapshots):
        reader.UpdateTimeStep(time)
        grid = reader.GetOutputDataObject(0)
        with h5py.File(path, "r") as fh:
            x = fh["x"][()]
            n = len(x)
            assert grid.GetNumberOfPoints() == n
            points = vtk_to_numpy(grid.GetPoints().GetData())
            assert np.array_equal(points[:, :dim], x)  # VTK's points are 3D: z = 0 in 2D
            assert np.all(points[:, dim:] == 0.0)
            point_data = grid.GetPointData()
            names = {point_data.GetArrayName(k) for k in range(point_data.GetNumberOfArrays())}
            assert names == set(fh)  # x too: meshio reads positions over time as a field
            for name in names:
                values, expected = vtk_to_numpy(point_data.GetArray(name)), fh[name][()]
                if expected.ndim == 2:  # a vector: VTK's have 3 components, z = 0 in 2D
                    assert np.all(values[:, expected.shape[1]:] == 0.0), name
                    values = values[:, :expected.shape[1]]
                assert np.array_equal(values, expected), name


def test_meshio_reads_the_snapshots_h5py_reads(run_dir: tuple[Path, int]) -> None:
    out, dim = run_dir
    snapshots = sorted((out / "snapshots").glob("*.h5"))
    with meshio.xdmf.TimeSeriesReader(out / "particles.xdmf") as reader:
        points, cells = reader.read_points_cells()  # the mesh of the first time
        assert reader.num_steps == len(snapshots) >= 3
        with h5py.File(snapshots[0], "r") as fh:
            assert points.shape == (len(fh["x"]), dim) and np.array_equal(points, fh["x"][()])
        assert [block.type for block in cells] == ["vertex"]
        assert np.array_equal(cells[0].data.ravel(), np.arange(len(points)))
        for k, path in enumerate(snapshots):
            time, point_data, cell_data = reader.read_data(k)
            with h5py.File(path, "r") as fh:
                assert time == fh.attrs["time"]
                assert set(point_data) == set(fh) and not cell_data  # x: the positions at this time
                for name in fh:
                    expected = fh[name][()]
                    assert point_data[name].dtype == expected.dtype and np.array_equal(point_data[name], expected), name


def test_the_vertices_are_listed_when_the_ids_are_not_the_row_numbers(tmp_path: Path) -> None:
    """Snapshots are in id order; ids other than 0..N-1 (none today) get the row numbers written out."""
    fields = {"x": np.array([[0.0, 0.0], [1.0, 0.5], [2.0, 1.0]]), "rho": np.array([1.0, 2.0, 3.0]),
              "id": np.array([11, 3, 7]), "kind": np.zeros(3, dtype=np.int64)}
    (tmp_path / "snapshots").mkdir()
    write_snapshot(tmp_path / "snapshots" / "snap_00000.h5", fields, 0.5, 10)
    assert write_xdmf(tmp_path / "particles.xdmf", [(0.5, "snapshots/snap_00000.h5")], fields)
    with meshio.xdmf.TimeSeriesReader(tmp_path / "particles.xdmf") as reader:
        points, cells = reader.read_points_cells()
        assert np.array_equal(cells[0].data.ravel(), [0, 1, 2])
        time, point_data, _ = reader.read_data(0)
    assert time == 0.5 and np.array_equal(point_data["id"], [3, 7, 11]) and np.array_equal(points, fields["x"][[1, 2, 0]])
    reader = vtkXdmfReader()
    reader.SetFileName(str(tmp_path / "particles.xdmf"))
    reader.Update()
    grid = reader.GetOutputDataObject(0)
    assert grid.GetNumberOfCells() == 3
    assert np.array_equal(vtk_to_numpy(grid.GetPointData().GetArray("rho")), [2.0, 3.0, 1.0])
