"""The commands on finished runs and on the machine: compare, picture, doctor."""
from __future__ import annotations

import sys
from pathlib import Path

import click

from cfdemrun.errors import SceneError

from .common import _fail, main


@main.command()
@click.argument("runs", nargs=-1, required=True, type=click.Path(file_okay=False, exists=True, path_type=Path))
@click.option("--out", "png", type=click.Path(dir_okay=False, path_type=Path), default=Path("runout_compare.png"),
              show_default=True, help="PNG to write (a CSV of the curves goes next to it)")
@click.option("--label", "labels", multiple=True, help="legend label per run, in order [default: scene name]")
def compare(runs, png, labels):
    """Runout against T of finished runs on the same axes (e.g. dry vs submerged)."""
    from cfdemrun.studies.compare import compare_runs

    try:
        table = compare_runs(list(runs), png, list(labels))
    except SceneError as exc:
        _fail(exc)
    click.echo(f"wrote {png} and {png.with_suffix('.csv')}")
    for _, row in table.iterrows():
        click.echo(f"  {row['label']}: final runout {row['final_runout']:.3f} at T = {row['end_T']:.2f}")


@main.command()
@click.argument("run", type=click.Path(file_okay=False, exists=True, path_type=Path))
@click.option("--T", "T", type=float, default=None, help="time in the run's units [default: the last snapshot]")
@click.option("--out", "png", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="PNG to write [default: RUN/picture_T<T>.png]")
def picture(run, T, png):
    """The particles coloured by speed over the water, as ParaView shows them (pyvista, off-screen)."""
    from cfdemrun.post.picture import picture as draw

    try:
        written = draw(run, T, png or run / f"picture_T{'end' if T is None else f'{T:g}'}.png")
    except SceneError as exc:
        _fail(exc)
    click.echo(f"wrote {written}")


@main.command()
def doctor():
    """Versions of every engine, what is missing and the command that fixes it."""
    from cfdemrun.engines.doctor import checks

    rows = checks()
    for row in rows:
        click.echo(f"[{'ok' if row['ok'] else 'MISSING'}] {row['name']}: {row['detail']}")
    sys.exit(0 if all(r["ok"] for r in rows) else 1)
