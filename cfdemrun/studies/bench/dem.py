"""How fast is the DEM: particle-steps per second per core of the dry collapse's release and of
the DEM inside the submerged collapse (cfdemSolverVOF), each beside LIGGGHTS alone on the same
beads doing the same thing (same contact law, walls and processor grid, no fix but gravity, the
walls and the gate, no output), on 1 and 2 ranks, one run after the other.

A run is cut where its gate stops: while the gate rises every step of the mesh forces a
neighbour rebuild about every 10 steps; after it the moving grains do (about every 15 steps at
the front's speed). Its references: LIGGGHTS alone from the settled column with the gate
rising, and from the run's last restart (the mass in motion, the gate gone as in the run). The
ratio of_engine is the in-run rate over that reference, the whole release's over the time the
engine alone would take for both parts. of_plain compares every row with LIGGGHTS alone on the
settled column, the gate shut (the rate the issue of Dec 2026 compared against). LIGGGHTS alone
also runs serially with thinner neighbour skins (the one setting of its own that could speed it
up and changes no physics: lists are rebuilt as soon as a grain has moved half the skin), and
the settled steps run on every other engine of this machine (Debian's, `make engine`'s builds).

The dry release also runs in the other rolling resistance model (row "release, rolling cdt" beside the
presets' epsd): the model's own cost, the same beads and steps.

A rate is the sum of LIGGGHTS' own "Loop time" lines of the log (the coupled run's DEM is
stepped between couplings, each stretch prints one). Results: dem_speed.csv, .json.
"""
from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pandas as pd

from cfdemrun.engines import liggghts
from cfdemrun.engines.process import mpi_command, run_engine
from cfdemrun.families.granular import geometry
from cfdemrun.families.granular import stages as granular
from cfdemrun.families.granular.case import common_context, gate_after_stop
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
OTHER_ROLLING_MODEL = {"epsd": "cdt", "cdt": "epsd", "epsd2": "epsd"}
LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def loop_rate(log: Path, steps: tuple[int, float] = (0, math.inf)) -> dict:
    """Particle-steps per second per core over the "Loop time" lines of a LIGGGHTS log, those
    whose stretch lies within steps (counted from the log's first run)."""
    seconds = work = 0.0
    ranks, step = 1, 0
    for line in log.read_text(errors="replace").splitlines():
        m = LOOP.match(line)
        if m:
            n = int(m[3])
            if steps[0] <= step and step + n <= steps[1]:
                seconds += float(m[1])
                ranks = int(m[2])
                work += n * int(m[4])
            step += n
    if seconds == 0:
        raise ValueError(f"no 'Loop time' line in {log} within steps {steps}")
    return {"loop_s": seconds, "particle_steps": work, "ranks": ranks,
            "particle_steps_per_s_per_core": work / seconds / ranks}


def _release_grid(plan) -> str:
    return "x".join(map(str, plan.stages[1].grid))


def _plain_script(scene, plan, run: Path, kind: str = "settled", skin_fraction: float | None = None) -> Path:
    """LIGGGHTS alone on run's beads, without the release's rest check, front dump and events:
    kind "settled" the settled column, gate shut; "rising" the same with the gate rising, for as
    long as it rises (PLAIN_STEPS at most); "flowing" from the release's last restart, the gate
    gone (at another neighbour skin / diameter if given)."""
    meshes = geometry.write_meshes(scene, plan, run)
    static = geometry.static_meshes(scene, "release", meshes)
    flowing = kind == "flowing"
    ctx = common_context(scene, plan) | {
        "what": {"settled": "the settled column, the gate shut", "rising": "the settled column, the gate rising",
                 "flowing": "the release's last restart, the mass in motion, the gate gone"}[kind],
        "walls": geometry.walls(scene, "release"),
        "static_meshes": static,
        "gate_stl": gate_after_stop(meshes, static) if flowing else meshes["gate"],
        "gate_speed": scene.gate.speed if kind == "rising" else 0,
        "grid": plan.stages[1].grid,
        "restart_in": f"restart/release_{plan.stages[1].steps}.restart" if flowing else "restart/settle.restart",
        "steps": min(plan.gate_stop_step(), PLAIN_STEPS) if kind == "rising" else PLAIN_STEPS,
    }
    if skin_fraction is not None:
        ctx["skin"] = skin_fraction * scene.material.diameter
    name = "in.plain" + ("" if kind == "settled" else f"_{kind}") + ("" if skin_fraction is None else f"_skin{skin_fraction:g}")
    script = run / name
    script.write_text(environment().get_template("liggghts/in.plain.j2").render(ctx))
    return script


def _run_plain(script: Path, n: int, engine: str | None = None, tag: str = "") -> dict:
    """Run a plain script (in.X, log.X<tag> beside it) on n ranks, with the engine in use or the
    binary engine; its loop rate."""
    log = script.with_name("log." + script.name.removeprefix("in.") + tag)
    run_engine(mpi_command(n, liggghts.command("-in", script.name, engine=engine)), script.parent, log,
               "plain LIGGGHTS", PLAIN_STEPS, show_progress=False)
    return loop_rate(log)


def _in_run_rows(name: str, scene, plan, run: Path, log: Path, n: int) -> list[dict]:
    """The run's DEM while the gate rises, after it and in all, each against LIGGGHTS alone on
    the same beads doing the same (rows "plain, <name> rising" and "... flowing")."""
    stop, grid = plan.gate_stop_step(), _release_grid(plan)
    refs = {kind: {"run": f"plain, {name} {kind}", "grid": grid} | _run_plain(_plain_script(scene, plan, run, kind), n)
            for kind in ("rising", "flowing")}
    parts = {"rising": loop_rate(log, (0, stop)), "flowing": loop_rate(log, (stop, math.inf))}
    rows = []
    for kind, part in parts.items():
        rows.append({"run": f"{name}, gate {kind}" if kind == "rising" else f"{name}, {kind}", "grid": grid} | part
                    | {"of_engine": part["particle_steps_per_s_per_core"] / refs[kind]["particle_steps_per_s_per_core"]})
    whole = loop_rate(log)
    engine_s = sum(part["particle_steps"] / (n * refs[kind]["particle_steps_per_s_per_core"])
                   for kind, part in parts.items())
    rows.append({"run": name, "grid": grid} | whole | {"of_engine": engine_s / whole["loop_s"]})
    return rows + list(refs.values())


def _with(scene, *sets: str):
    return build_scene(apply_sets(scene.model_dump(mode="json"), list(sets)))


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
        echo(f"  dry collapse release to T = {RELEASE_T:g} on {n} rank(s), then LIGGGHTS alone on its beads")
        granular.run(scene, run, np=n, force=True, progress=False)
        plan = make_plan(scene, n)
        rows += _in_run_rows("release", scene, plan, run, run / "log.release", n)
        grid = _release_grid(plan)
        # the same release in the other rolling resistance model: what the presets' choice costs (issue 40)
        other = OTHER_ROLLING_MODEL[scene.material.rolling_model]
        echo(f"  the same release in rolling resistance {other} on {n} rank(s)")
        other_run = out / f"collapse_{other}_np{n}"
        granular.run(_with(scene, f"material.rolling_model={other}"), other_run, np=n, force=True, progress=False)
        rows.append({"run": f"release, rolling {other}", "grid": grid} | loop_rate(other_run / "log.release"))
        echo(f"  LIGGGHTS alone, {PLAIN_STEPS} steps on the settled column, {n} rank(s)")
        plain_in = _plain_script(scene, plan, run)
        rows.append({"run": "plain", "grid": grid} | _run_plain(plain_in, n))
        for k, (name, other) in enumerate(others.items()):
            echo(f"  {name} alone, the same {PLAIN_STEPS} steps, {n} rank(s)")
            rows.append({"run": f"plain, {name}", "grid": grid} | _run_plain(plain_in, n, other, f".engine{k}"))
        for skin in PLAIN_SKINS if n == 1 else ():
            echo(f"  LIGGGHTS alone, skin {skin:g} d, {PLAIN_STEPS} steps, 1 rank")
            rows.append({"run": f"plain, skin {skin:g} d", "grid": grid}
                        | _run_plain(_plain_script(scene, plan, run, skin_fraction=skin), n))
        echo(f"  submerged collapse to T = {COUPLED_T:g} on {n} rank(s), then LIGGGHTS alone on its beads")
        wet = out / f"collapse_submerged_np{n}"
        granular.run(wet_scene, wet, np=n, force=True, progress=False)
        rows += _in_run_rows("coupled", wet_scene, make_plan(wet_scene, n), wet, wet / CFD_DIR / "log.liggghts", n)
    table = pd.DataFrame(rows)
    plain = table[table["run"] == "plain"].set_index("ranks")["particle_steps_per_s_per_core"]
    table["of_plain"] = table["particle_steps_per_s_per_core"] / table["ranks"].map(plain)
    table.to_csv(out / "dem_speed.csv", index=False)
    info = {"engine": engine, "release_T": RELEASE_T, "coupled_T": COUPLED_T, "plain_steps": PLAIN_STEPS,
            "skin_fraction": scene.numerics.skin_fraction, "plain_skins": PLAIN_SKINS, "rows": table.to_dict(orient="records")}
    (out / "dem_speed.json").write_text(json.dumps(info, indent=2))
    return table, info
