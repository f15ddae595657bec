"""`collector_paused`: the cyclic collector is off inside the block and as before after it;
`tenure` moves what is tracked to the oldest generation unless the process froze objects."""

from __future__ import annotations

import gc

import pytest

from rdsl.ast_spec.gc_pause import collector_paused, tenure


@pytest.mark.parametrize("enabled", [True, False])
def test_the_collector_is_paused_inside_and_restored_after(enabled: bool) -> None:
    was = gc.isenabled()
    (gc.enable if enabled else gc.disable)()
    try:
        with collector_paused():
            assert not gc.isenabled()
        assert gc.isenabled() == enabled
        with pytest.raises(ValueError), collector_paused(tenure_after=True):
            raise ValueError
        assert gc.isenabled() == enabled
    finally:
        (gc.enable if was else gc.disable)()


def test_what_the_block_built_is_tenured() -> None:
    gc.collect()
    with collector_paused(tenure_after=True):
        built = [[i] for i in range(5_000)]
        assert gc.get_count()[0] >= 5_000
    young = gc.get_count()[0]
    assert young < 1_000 and len(built) == 5_000


def test_objects_frozen_by_the_process_stay_frozen() -> None:
    gc.collect()
    gc.freeze()
    try:
        frozen = gc.get_freeze_count()
        tenure()
        assert gc.get_freeze_count() == frozen
    finally:
        gc.unfreeze()
