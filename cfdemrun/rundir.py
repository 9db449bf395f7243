"""The run directory every scene shares: scene.yaml, status.json, plan.json; claimed without
destroying anything unless --force, continued with --resume."""
from __future__ import annotations

import json
import shutil
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from cfdemrun.errors import SceneError

STATUS = "status.json"


@dataclass
class Result:
    """What a finished run left in its directory, with the headline numbers loaded."""

    path: Path
    summary: dict
    tables: dict[str, pd.DataFrame] = field(default_factory=dict)

    @property
    def runout(self) -> pd.DataFrame:
        return self.tables["runout"]


def prepare_directory(scene, out: Path, force: bool, resume: bool, extend=None) -> dict:
    """Claims the run directory without destroying anything unless --force was given.

    scene: any family's scene (it has to_yaml). --resume with a changed scene goes to
    extend(scene, out, scene_file) where the family allows some changes (a later end), and is
    refused otherwise."""
    scene_file = out / "scene.yaml"
    if out.exists() and any(out.iterdir()):
        if resume:
            if not scene_file.exists():
                raise SceneError([f"--resume: {out} holds no cfdemrun run (no scene.yaml)"])
            if scene_file.read_text() != scene.to_yaml():
                if extend is None:
                    raise SceneError([f"--resume: the scene differs from the one run in {out}; "
                                      "use --force to start it again"])
                return extend(scene, out, scene_file)
            return load_status(out)
        if not force:
            raise SceneError([f"out: {out} already holds files; use --force to replace them "
                              "or --resume to continue the run"])
        if scene_file.exists() or (out / STATUS).exists():
            shutil.rmtree(out)
        else:
            raise SceneError([f"out: {out} is not a cfdemrun run directory; refusing to delete it"])
    out.mkdir(parents=True, exist_ok=True)
    scene_file.write_text(scene.to_yaml())
    return {}


def load_status(out: Path) -> dict:
    path = out / STATUS
    return json.loads(path.read_text()) if path.exists() else {}


def save_status(out: Path, status: dict) -> None:
    tmp = out / (STATUS + ".tmp")
    tmp.write_text(json.dumps(status, indent=2))
    tmp.replace(out / STATUS)
