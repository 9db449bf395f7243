import shutil

import pytest

needs_liggghts = pytest.mark.skipif(shutil.which("liggghts") is None, reason="liggghts not installed (make setup)")
