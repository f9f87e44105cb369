"""docs/python.md runs as written: its ```python blocks, in order, in one namespace."""

import os
import re
from pathlib import Path

DOC = Path(__file__).resolve().parents[2] / "docs" / "python.md"


def test_python_md_code_blocks_run(tmp_path, capsys):
    blocks = re.findall(r"^```python\n(.*?)^```$", DOC.read_text(), flags=re.S | re.M)
    assert len(blocks) >= 4
    namespace = {}
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        for number, block in enumerate(blocks, 1):
            exec(compile(block, f"{DOC.name}, block {number}", "exec"), namespace)
    finally:
        os.chdir(cwd)
    printed = capsys.readouterr().out
    assert "E[gap] sqrt(N)/H = " in printed and "is not the expert's action" in printed
