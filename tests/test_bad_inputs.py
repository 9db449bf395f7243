"""Bad input, as a user types it, across every scene family and the file and command-line errors:
each is refused before anything is launched - exit code 2, a few lines that name the problem, no
traceback - and nothing is written or removed, neither in the working directory nor in --out."""
import pytest
from click.testing import CliRunner

from cfdemrun.cli import main

# (command line, what the error must name). Values are typed as a user would type them.
GRANULAR = [
    ("collapse --set material.diameter=-1", "material.diameter"),
    ("collapse --set material.diameter=0", "material.diameter"),
    ("collapse --set material.diameter=1e-9", "particles"),
    ("collapse --set material.density=0", "material.density"),
    ("collapse --set material.youngs_modulus=-5e6", "material.youngs_modulus"),
    ("collapse --set material.poisson_ratio=0.7", "material.poisson_ratio"),
    ("collapse --set material.restitution=1.5", "material.restitution"),
    ("collapse --set material.friction_particle=-0.2", "material.friction_particle"),
    ("collapse --set material.friction_wall=nan", "material.friction_wall"),
    ("collapse --set material.friction_gate=inf", "material.friction_gate"),
    ("collapse --set material.bogus=1", "material.bogus"),
    ("collapse --set geometry.column_length=0", "geometry.column_length"),
    ("collapse --set geometry.column_height=-0.01", "geometry.column_height"),
    ("collapse --set geometry.tank_length=0.05", "geometry.tank_length"),
    ("collapse --set geometry.width=-1", "geometry.width"),
    ("collapse --set geometry.kind=cone", "geometry.kind"),
    ("slide --set geometry.slope_angle_deg=95", "geometry.slope_angle_deg"),
    ("slide --set geometry.slope_toe=-0.1", "geometry.slope_toe"),
    ("collapse --set gate.speed=0", "gate.speed"),
    ("collapse --set numerics.timestep=0", "numerics.timestep"),
    ("collapse --set numerics.timestep=1e-3", "Rayleigh"),
    ("collapse --set numerics.rayleigh_fraction=5", "numerics.rayleigh_fraction"),
    ("collapse --set numerics.settle_time=-1", "numerics.settle_time"),
    ("collapse --set numerics.seed=0", "numerics.seed"),
    ("collapse --set numerics.packing=0.55", "numerics.packing: 0.55 is beyond what settling reaches"),
    ("collapse --set numerics.packing=0.6 --set numerics.settle_friction=0.1", "numerics.packing"),
    ("collapse --set numerics.packing=0.6 --set numerics.settle_rolling_friction=0.45",
     "numerics.settle_rolling_friction: the packing's calibration"),
    ("collapse --set numerics.settle_rolling_friction=2", "numerics.settle_rolling_friction"),
    ("collapse --set end_T=-1", "end_T"),
    ("collapse --set end_T=banana", "end_T"),
    ("collapse --set end_T=4 --set outputs.profiles_T=[0,100]", "outputs.profiles_T"),
    ("collapse --set outputs.runout_every_T=0", "outputs.runout_every_T"),
    ("collapse --set rest.max_T=-1", "rest.max_T"),
    ("collapse --set name=a/b", "name"),
    ("collapse --submerged --set fluid.water_depth=-1", "fluid.water_depth"),
    ("collapse --submerged --set fluid.cell=0", "fluid.cell"),
    ("collapse --submerged --set fluid.cell=1e-5", "fluid.cell"),
    ("collapse --submerged --set fluid.coupling_interval=0", "fluid.coupling_interval"),
    ("collapse --submerged --set fluid.max_courant=2", "fluid.max_courant"),
    ("collapse --submerged --set fluid.water_viscosity=-1e-3", "fluid.water_viscosity"),
    ("slide --submerged --set fluid.turbulence=LES", "fluid.turbulence"),
    ("slide --submerged --set fluid.drag=Stokes", "fluid.drag"),
]
DAMBREAK = [
    ("dambreak --cell -0.01", "mesh.cell"),
    ("dambreak --cell 0.2", "mesh.cell"),
    ("dambreak --set mesh.cell=1e-5", "mesh.cell"),
    ("dambreak --set numerics.max_courant=1.2", "numerics.max_courant"),
    ("dambreak --set end_T=0", "end_T"),
    ("dambreak --set end_T=3", "outputs.profiles_T"),
    ("dambreak --set tank.colour=red", "tank.colour"),
    ("dambreak --set tank.column_length=2", "tank.column_length"),
    ("dambreak --set fluids.water_density=-997", "fluids.water_density"),
    ("dambreak --set sensors.wave_probe_x=[5]", "sensors.wave_probe_x"),
    ("dambreak --set tank.dims=4d", "tank.dims"),
]
BEAD = [
    ("settle --set diameter=-1", "diameter"),
    ("settle --set density=0", "density"),
    ("settle --set dt_dem=0", "dt_dem"),
    ("settle --set cell=-0.001", "cell"),
    ("settle --set cell=1e-6", "cell"),
    ("settle --set cell=3e-4", "cell"),
    ("settle --set end_time=nan", "end_time"),
    ("settle --set end_time=1e-6", "end_time"),
    ("settle --set coupling_interval=0", "coupling_interval"),
    ("settle --set coupling_interval=2.5", "coupling_interval"),
    ("settle --set smoothing_radius=1e-4", "smoothing_radius"),
    ("settle --set restitution=1.5", "restitution"),
    ("settle --set water.mu=0", "water.mu"),
    ("settle --set air.rho=-1", "air.rho"),
    ("settle --set drag_model=Stokes", "drag_model"),
    ("settle --set void_fraction_model=voronoi", "void_fraction_model"),
    ("settle --set drop_height=1", "drop_height"),
    ("settle --set box=[0,0.004,0.008]", "box"),
    ("settle --set cfd_steps_per_coupling=2 --set exchanges_per_cfd_step=2", "exchanges_per_cfd_step"),
    ("settle --set two_way=maybe", "two_way"),
    ("settle --set bogus=1", "bogus"),
    ("settle --np 64", "np"),
    ("suspension --set n_particles=0", "n_particles"),
    ("suspension --set fill_z=[0.002,0.001]", "fill_z"),
    ("suspension --set water_depth=0.0039", "water_depth"),
    ("suspension --set n_outer=0", "n_outer"),
    # a settled bed's pore pressure felt a 1e-4 s CFD step late: the tall fluidised bed diverged
    ("suspension --set coupling_interval=20", "coupling_interval"),
]
COMMAND_LINE = [
    ("collapse --set material.diameter", "--set"),
    ("collapse --set =1", "--set"),
    ("collapse --np 0", "--np"),
    ("collapse --np two", "--np"),
    ("collapse --bogus", "--bogus"),
    ("sweep", "SWEEP_FILE"),
]


FILES = [
    ("run missing.yaml", "does not exist", {}),
    ("run scene.yaml", "not UTF-8", {"scene.yaml": bytes(range(256))}),
    ("run scene.yaml", "not valid YAML", {"scene.yaml": b"geometry: [1, 2\n"}),
    ("run scene.yaml", "mapping", {"scene.yaml": b"- 1\n- 2\n"}),
    ("run scene.yaml", "preset", {"scene.yaml": b"preset: avalanche\n"}),
    ("run scene.yaml", "family", {"scene.yaml": b"family: cfd\n"}),
    ("run scene.yaml", "family", {"scene.yaml": b"family: granular\npreset: settle\n"}),
    ("run scene.yaml", "mesh.cell", {"scene.yaml": b"preset: dambreak\nmesh:\n  cell: -1\n"}),
    ("run scene.yaml", "diameter", {"scene.yaml": b"preset: settle\ndiameter: -2.0e-4\n"}),
    ("run scene.yaml", "geometry.column_length", {"scene.yaml": b"preset: collapse\ngeometry:\n  column_length: 0.5\n"}),
    ("run scene.yaml", "water_depth", {"scene.yaml": b"preset: fluidise\nwater_depth: 0.004\n"}),
    ("run scene.yaml", "velocities", {"scene.yaml": b"preset: fluidise\nvelocities: []\n"}),
    ("run scene.yaml", "velocities", {"scene.yaml": b"preset: fluidise\nvelocities: [0.001, -0.001]\n"}),
    ("run scene.yaml", "end_time", {"scene.yaml": b"preset: fluidise\nend_time: 0.3\n"}),
    ("run scene.yaml", "fill_z", {"scene.yaml": b"preset: fluidise\ngrid_z: 0.0029\n"}),
    ("run scene.yaml", "probe_z", {"scene.yaml": b"preset: fluidise\nprobe_z: [0.004, 0.001]\n"}),
    ("sweep missing.yaml", "does not exist", {}),
    ("sweep sweep.yaml", "not UTF-8", {"sweep.yaml": bytes(range(256))}),
    ("sweep sweep.yaml", "unknown key", {"sweep.yaml": b"base: {preset: collapse}\ngird: {end_T: [1]}\n"}),
    ("sweep sweep.yaml", "grid", {"sweep.yaml": b"base: {preset: collapse}\n"}),
    ("sweep sweep.yaml", "point", {"sweep.yaml": b"base: {preset: settle}\ngrid: {diameter: [2.0e-4, -1]}\n"}),
    ("sweep sweep.yaml", "family", {"sweep.yaml": b"base: {family: fluid}\ngrid: {end_T: [1]}\n"}),
]
CASES = [(cmd, field, {}) for cmd, field in GRANULAR + DAMBREAK + BEAD + COMMAND_LINE] + FILES


def _tree(root):
    return {p.relative_to(root): (p.read_bytes() if p.is_file() else None) for p in sorted(root.rglob("*"))}


def test_there_are_at_least_sixty_of_them():
    assert len(CASES) >= 60


@pytest.mark.parametrize("command, names, files", CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_refused_with_exit_2_and_touches_nothing(tmp_path, monkeypatch, command, names, files):
    monkeypatch.chdir(tmp_path)
    for name, data in files.items():
        (tmp_path / name).write_bytes(data)
    finished = tmp_path / "finished"  # an --out that holds a run: a refused command must leave it
    finished.mkdir()
    (finished / "scene.yaml").write_text("a finished run\n")
    (finished / "status.json").write_text('{"state": "done"}\n')
    before = _tree(tmp_path)
    args = command.split()
    if args[0] not in ("sweep",) and not any(a.startswith("--bogus") for a in args):
        args += ["--out", str(finished), "--force"]
    res = CliRunner().invoke(main, args)
    assert res.exit_code == 2, res.output
    assert "Traceback" not in res.output and res.exception is None or isinstance(res.exception, SystemExit)
    lines = [line for line in res.output.splitlines() if line.strip()]
    assert 1 <= len(lines) <= 6, res.output
    assert names in res.output, res.output
    assert _tree(tmp_path) == before
