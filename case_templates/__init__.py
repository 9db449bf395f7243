"""Case templates (Jinja, *.j2), installed as the package data cfdemrun.case_templates; see
cfdemrun/templates.py. This file only makes the folder a package that an editable install maps."""
