"""Post-processing on synthetic particles, where the right answer is known."""
import numpy as np
import pytest

from cfdemrun.io.dumps import frames, read_frame
from cfdemrun.post import mass
from cfdemrun.io.vtk import write_particles

D = 1e-3


def row_of_particles(n, x0=0.0):
    return np.column_stack([x0 + D * np.arange(n), np.full(n, 0.5 * D), np.full(n, D / 2)])


def test_isolated_grains_are_not_part_of_the_front():
    pile = row_of_particles(20)
    stray = np.array([[0.05, 0.5 * D, D / 2]])
    xyz = np.vstack([pile, stray])
    mask = mass.connected_mass(xyz, D, width=2 * D)
    assert mask.sum() == 20 and not mask[-1]
    assert mass.front_position(xyz, D, 2 * D) == pytest.approx(19 * D + D / 2)


def test_contacts_across_the_periodic_width_connect():
    a = np.array([[0.0, 0.05 * D, 0.0], [D * 0.5, 1.95 * D, 0.0]])  # 0.1 D apart across y = 0
    assert mass.connected_mass(a, D, width=2 * D).all()


def test_surface_profile_and_deposit_angle_of_a_wedge():
    x = np.linspace(0, 0.1, 400)
    xs, zs = np.meshgrid(x, np.linspace(0, 0.05, 200))
    keep = zs <= 0.05 - 0.5 * xs  # a wedge of slope 0.5
    xc, top = mass.surface_profile(xs[keep], zs[keep] - D / 2, D, 0.1)
    assert np.nanmax(top) == pytest.approx(0.05, abs=D)
    assert mass.deposit_angle(xc, top) == pytest.approx(np.degrees(np.arctan(0.5)), abs=1.0)


def test_dump_frames_sorted_by_integer_step(tmp_path):
    for step in (1000, 200, 30):
        (tmp_path / f"front_{step}.txt").write_text(
            f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff pp ff\n0 1\n0 1\n0 1\n"
            "ITEM: ATOMS id x y z\n1 0.1 0.2 0.3\n")
    paths = frames(tmp_path)
    assert [p.name for p in paths] == ["front_30.txt", "front_200.txt", "front_1000.txt"]
    step, f = read_frame(paths[-1])
    assert step == 1000 and f["z"][0] == pytest.approx(0.3)


def test_vtp_is_readable_by_pyvista(tmp_path):
    pv = pytest.importorskip("pyvista")
    n = 5
    frame = {"id": np.arange(1, n + 1), "x": np.arange(n) * 1.0, "y": np.zeros(n), "z": np.ones(n),
             "vx": np.ones(n), "vy": np.zeros(n), "vz": -np.ones(n), "radius": np.full(n, 0.5)}
    write_particles(tmp_path / "p.vtp", frame)
    mesh = pv.read(tmp_path / "p.vtp")
    assert mesh.n_points == n
    assert np.allclose(mesh["velocity"][:, 2], -1) and np.allclose(mesh.points[:, 0], np.arange(n))


def test_particles_pvd_is_a_time_series_pyvista_opens(tmp_path):
    pv = pytest.importorskip("pyvista")
    from cfdemrun.io.vtk import write_series

    n, series = 4, []
    for k, t in enumerate((0.0, 0.07, 0.14)):
        frame = {"id": np.arange(1, n + 1), "type": np.ones(n), "x": np.arange(n) + k, "y": np.zeros(n),
                 "z": np.ones(n), "vx": np.full(n, k), "vy": np.zeros(n), "vz": np.zeros(n),
                 "radius": np.full(n, 4e-4), "fx": np.zeros(n), "fy": np.zeros(n), "fz": np.full(n, -1e-5)}
        (tmp_path / "vtk").mkdir(exist_ok=True)
        write_particles(tmp_path / "vtk" / f"p{k}.vtp", frame)
        series.append((t, tmp_path / "vtk" / f"p{k}.vtp"))
    write_series(tmp_path / "particles.pvd", series[::-1])  # any order in, time order out
    reader = pv.get_reader(tmp_path / "particles.pvd")
    assert reader.time_values == pytest.approx([0.0, 0.07, 0.14])
    reader.set_active_time_value(0.14)
    mesh = reader.read()[0]
    assert {"radius", "velocity", "force", "type", "id"} <= set(mesh.point_data)
    assert np.allclose(mesh["velocity"][:, 0], 2) and np.allclose(mesh["force"][:, 2], -1e-5)


@pytest.mark.parametrize("form", ["ascii", "binary", "ascii.gz", "binary.gz"])
def test_fields_read_in_every_form_openfoam_writes(tmp_path, form):
    """internalField of volScalarField and volVectorField files as OpenFOAM writes them with
    writeFormat ascii or binary and writeCompression on (name.gz), nonuniform and uniform."""
    import gzip

    from foamlib import FoamFieldFile

    from cfdemrun.io.foam import read_internal_scalar, read_internal_vector, time_dirs

    fmt = form.split(".")[0]
    d = tmp_path / "0.5"
    d.mkdir()
    vectors = np.arange(12.0).reshape(4, 3)
    for name, cls, value in (("U", "volVectorField", vectors), ("alpha.water", "volScalarField", np.linspace(0, 1, 4)),
                             ("p", "volScalarField", 2.5)):
        f = FoamFieldFile(d / name)
        f["FoamFile"] = {"version": 2.0, "format": fmt, "class": cls, "object": name}
        f["dimensions"] = [0, 0, 0, 0, 0, 0, 0]
        f.internal_field = value
        f["boundaryField"] = {}
        if form.endswith(".gz"):
            (d / f"{name}.gz").write_bytes(gzip.compress((d / name).read_bytes()))
            (d / name).unlink()
    assert list(time_dirs(tmp_path, "U")) == [0.5]
    assert np.allclose(read_internal_vector(d / "U", 4), vectors)
    assert np.allclose(read_internal_scalar(d / "alpha.water"), np.linspace(0, 1, 4))
    assert np.allclose(read_internal_scalar(d / "p", 4), 2.5)  # uniform: one value for every cell
    with pytest.raises(ValueError, match="5 cells"):
        read_internal_vector(d / "U", 5)


@pytest.mark.parametrize("corners", [(1.0, 3.0, 5.0), (1.8, 1.8, 4.6)])
def test_regime_fit_finds_the_corners_of_a_noisy_front(corners):
    """A front that accelerates, runs steadily and stops (or one with no steady phase), sampled
    every 0.1 T with the scatter a front of grains has (+/- 25 % of its peak speed)."""
    from cfdemrun.post.regimes import fit_regimes
    T = np.arange(0, 7.0, 0.1)
    speed = 0.35 * np.interp(T, [0, corners[0], corners[1], corners[2]], [0, 1, 1, 0], right=0)
    x = np.concatenate([[0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(T))])
    noisy = x + 0.25 * 0.35 * 0.1 * np.random.default_rng(7).standard_normal(len(T))
    r = fit_regimes(T, noisy)
    assert (r.accel_end_T, r.decel_start_T, r.stop_T) == pytest.approx(corners, abs=0.3)
    assert r.peak_speed == pytest.approx(0.35, rel=0.15)
