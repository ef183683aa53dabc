"""The XDMF index a run writes (for ParaView) read by an independent reader, VTK's XDMF 2 reader
(the one ParaView uses): at every output time it gives the positions and every field of the
snapshot that h5py reads from the HDF5 file, value for value."""
from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
import pytest
from conftest import small_tank
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline
from vtkmodules.vtkIOXdmf2 import vtkXdmfReader

import sphfw
from sphfw.config import resolve


def scene(dim: int):  # type: ignore[no-untyped-def]
    """A coarse tank to t = 0.06 s with an output every 0.02 s: four snapshots."""
    data = small_tank(dx=0.1)
    if dim == 3:
        data["scene"].update(gravity=[0.0, 0.0, -9.81], dimension=3,
                             fluid=[{"box": {"lower": [0.0, 0.0, 0.0], "upper": [0.3, 0.3, 0.3]}}],
                             walls=[{"inner": {"lower": [0.0, 0.0, 0.0], "upper": [0.3, 0.3, 0.45]}, "layers": 3}])
    data["run"]["t_end"], data["output"]["every"] = 0.06, 0.02
    return resolve(data, source="test")


@pytest.mark.parametrize("dim", [2, 3])
def test_vtk_reads_the_snapshots_h5py_reads(tmp_path: Path, dim: int) -> None:
    out = sphfw.run(scene(dim), tmp_path / "run", progress=False).outdir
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
            assert names == set(fh) - {"x"}
            for name in names:
                values, expected = vtk_to_numpy(point_data.GetArray(name)), fh[name][()]
                if expected.ndim == 2:  # a vector: VTK's have 3 components, z = 0 in 2D
                    assert np.all(values[:, expected.shape[1]:] == 0.0), name
                    values = values[:, :expected.shape[1]]
                assert np.array_equal(values, expected), name
