"""The case templates (case_templates/ of the source tree, cfdemrun/case_templates in an
installed package) and the one Jinja environment that renders them: StrictUndefined, so a
value a template needs and the context lacks is an error, never an empty string."""
from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

import jinja2


def _template_root() -> Path:
    if "CFDEMRUN_TEMPLATES" in os.environ:
        return Path(os.environ["CFDEMRUN_TEMPLATES"])
    # pyproject.toml maps the top-level case_templates/ to the package cfdemrun.case_templates, so
    # the same lookup serves a checkout (editable install) and a wheel.
    return Path(str(resources.files("cfdemrun.case_templates")))


TEMPLATES = _template_root()


def environment() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(TEMPLATES)),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
        comment_start_string="{##",
        comment_end_string="##}",
    )


def render_templates(template_dirs: list[str], ctx: dict, out: Path) -> Path:
    """Renders every *.j2 of the template directories into out; a later directory's file
    replaces an earlier one's of the same relative path (scenes built on scene 4)."""
    env = environment()
    chosen = {}
    for tdir in template_dirs:
        base = TEMPLATES / tdir
        for src in sorted(base.rglob("*.j2")):
            chosen[src.relative_to(base).as_posix()] = f"{tdir}/{src.relative_to(base).as_posix()}"
    for rel, name in sorted(chosen.items()):
        target = out / Path(rel).with_suffix("")
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(env.get_template(name).render(**ctx))
    return out
