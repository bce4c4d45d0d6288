"""Run by `make test` after `make notebooks`: the committed notebooks' outputs are those the
chapters give now (the comparison nbval makes, without executing every notebook twice)."""

import pytest
from notebook_outputs import ROOT, differences

COMMITTED = sorted((ROOT / "notebooks").glob("*.ipynb"))


@pytest.mark.parametrize("notebook", COMMITTED, ids=lambda p: p.stem)
def test_committed_outputs_are_reproduced(notebook):
    executed = ROOT / "build" / "notebooks" / notebook.name
    assert executed.exists(), f"{executed} missing: run make notebooks first"
    found = differences(notebook, executed)
    assert not found, f"{notebook.name}:\n" + "\n".join(found)
