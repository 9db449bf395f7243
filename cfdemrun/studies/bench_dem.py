"""How fast is the DEM: particle-steps per second per core of the dry collapse's release and of
the DEM inside the submerged collapse (cfdemSolverVOF), beside LIGGGHTS alone on the same
settled beads (same contact law, walls and processor grid, the gate shut, no fix but gravity
and the walls, no output), on 1 and 2 ranks, one run after the other. LIGGGHTS alone also runs
serially with thinner neighbour skins (the one setting of its own that could speed it up and
that changes no physics: lists are rebuilt as soon as a grain has moved half the skin), and
the same plain steps run on every other engine of this machine (Debian's, `make engine`'s builds).

The releases run to a fixed T (the gate's rise and the flow, where neighbour lists are rebuilt
most often); a rate is the sum of LIGGGHTS' own "Loop time" lines of the log (the coupled run's
DEM is stepped between couplings, each stretch prints one). Results: dem_speed.csv, .json.
"""
from __future__ import annotations

import json
import re
from pathlib import Path

import pandas as pd

from cfdemrun.engines import liggghts
from cfdemrun.engines.process import mpi_command, run_engine
from cfdemrun.families.granular import geometry
from cfdemrun.families.granular import stages as granular
from cfdemrun.families.granular.case import common_context
from cfdemrun.families.granular.fluid_case import CFD_DIR
from cfdemrun.families.granular.plan import make_plan
from cfdemrun.families.granular.scene import build_scene, load_preset
from cfdemrun.scenefile import apply_sets
from cfdemrun.templates import environment

RELEASE_T = 2.0
COUPLED_T = 1.0
PLAIN_STEPS = 3000
PLAIN_SKINS = (0.15, 0.1)  # neighbour skin / diameter beside the preset's numerics.skin_fraction
RANKS = (1, 2)
LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def loop_rate(log: Path) -> dict:
    """Particle-steps per second per core over every "Loop time" line of a LIGGGHTS log."""
    seconds = work = 0.0
    ranks = 1
    for line in log.read_text(errors="replace").splitlines():
        m = LOOP.match(line)
        if m:
            seconds += float(m[1])
            ranks = int(m[2])
            work += int(m[3]) * int(m[4])
    if seconds == 0:
        raise ValueError(f"no 'Loop time' line in {log}")
    return {"loop_s": seconds, "particle_steps": work, "ranks": ranks,
            "particle_steps_per_s_per_core": work / seconds / ranks}


def _release_grid(plan) -> str:
    return "x".join(map(str, plan.stages[1].grid))


def _plain_script(scene, plan, run: Path, skin_fraction: float | None = None) -> Path:
    """LIGGGHTS alone on run's settled column: the release's set-up without its gate motion,
    rest check, front dump and events (at another neighbour skin / diameter if given)."""
    meshes = geometry.write_meshes(scene, plan, run)
    ctx = common_context(scene, plan) | {
        "walls": geometry.walls(scene, "release"),
        "static_meshes": geometry.static_meshes(scene, "release", meshes),
        "gate_stl": meshes["gate"],
        "grid": plan.stages[1].grid,
        "restart_in": "restart/settle.restart",
        "steps": PLAIN_STEPS,
    }
    if skin_fraction is not None:
        ctx["skin"] = skin_fraction * scene.material.diameter
    script = run / ("in.plain" if skin_fraction is None else f"in.plain_skin{skin_fraction:g}")
    script.write_text(environment().get_template("liggghts/in.plain.j2").render(ctx))
    return script


def _run_plain(script: Path, n: int, engine: str | None = None, tag: str = "") -> dict:
    """Run a plain script (in.X, log.X<tag> beside it) on n ranks, with the engine in use or the
    binary engine; its loop rate."""
    log = script.with_name("log." + script.name.removeprefix("in.") + tag)
    run_engine(mpi_command(n, liggghts.command("-in", script.name, engine=engine)), script.parent, log,
               "plain LIGGGHTS", PLAIN_STEPS, show_progress=False)
    return loop_rate(log)


def bench_dem_speed(out: Path, echo=print, sets: tuple[str, ...] = ()) -> tuple[pd.DataFrame, dict]:
    """sets: extra --set lines on both presets (a smaller column for a quick look)."""
    out.mkdir(parents=True, exist_ok=True)
    scene = build_scene(apply_sets(load_preset("collapse"), [f"end_T={RELEASE_T:g}", "outputs.vtk=false",
                                                              "outputs.plots=false", "outputs.profiles_T=[0,1,2]",
                                                              "outputs.velocity_T=[1,2]", *sets]))
    wet_scene = build_scene(apply_sets(load_preset("collapse_submerged"), [
        f"end_T={COUPLED_T:g}", "outputs.vtk=false", "outputs.plots=false", "outputs.profiles_T=[0,1]",
        "outputs.velocity_T=[1]", "outputs.forces_T=[]", *sets]))
    rows = []
    engine = liggghts.choice()
    echo(f"  the engine in use: {engine['binary']} ({engine['why']})")
    # the plain steps also on every other engine here, side by side with the one in use
    others = {f"build {Path(b).parents[1].name}": b for b in liggghts.cached_builds() if b != engine["binary"]}
    if engine["engine"] != "debian":
        others["Debian's engine"] = liggghts.debian_binary()
    for n in RANKS:
        run = out / f"collapse_np{n}"
        echo(f"  dry collapse release to T = {RELEASE_T:g} on {n} rank(s)")
        granular.run(scene, run, np=n, force=True, progress=False)
        plan = make_plan(scene, n)
        rows.append({"run": "release", "grid": _release_grid(plan)} | loop_rate(run / "log.release"))
        grid = rows[-1]["grid"]
        echo(f"  LIGGGHTS alone, {PLAIN_STEPS} steps on the settled column, {n} rank(s)")
        plain_in = _plain_script(scene, plan, run)
        rows.append({"run": "plain", "grid": grid} | _run_plain(plain_in, n))
        for k, (name, other) in enumerate(others.items()):
            echo(f"  {name} alone, the same {PLAIN_STEPS} steps, {n} rank(s)")
            rows.append({"run": f"plain, {name}", "grid": grid} | _run_plain(plain_in, n, other, f".engine{k}"))
        for skin in PLAIN_SKINS if n == 1 else ():
            echo(f"  LIGGGHTS alone, skin {skin:g} d, {PLAIN_STEPS} steps, 1 rank")
            rows.append({"run": f"plain, skin {skin:g} d", "grid": grid}
                        | _run_plain(_plain_script(scene, plan, run, skin), n))
        echo(f"  submerged collapse to T = {COUPLED_T:g} on {n} rank(s)")
        wet = out / f"collapse_submerged_np{n}"
        granular.run(wet_scene, wet, np=n, force=True, progress=False)
        rows.append({"run": "coupled", "grid": _release_grid(make_plan(wet_scene, n))} | loop_rate(wet / CFD_DIR / "log.liggghts"))
    table = pd.DataFrame(rows)
    plain = table[table["run"] == "plain"].set_index("ranks")["particle_steps_per_s_per_core"]
    table["of_plain"] = table["particle_steps_per_s_per_core"] / table["ranks"].map(plain)
    table.to_csv(out / "dem_speed.csv", index=False)
    info = {"engine": engine, "release_T": RELEASE_T, "coupled_T": COUPLED_T, "plain_steps": PLAIN_STEPS,
            "skin_fraction": scene.numerics.skin_fraction, "plain_skins": PLAIN_SKINS, "rows": table.to_dict(orient="records")}
    (out / "dem_speed.json").write_text(json.dumps(info, indent=2))
    return table, info
