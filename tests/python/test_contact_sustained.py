"""Sustained contact resolved per step: the automatic T-bone example is one impact plus a
contact record, not a train of impulse events (it was 15, then 21 with the struck-face
plane, one every penetration time while the outlines overlapped)."""

from __future__ import annotations

from case_helpers import EXAMPLES, requires_core
from crashrecon.case import load_case
from crashrecon.compile import compile_case


@requires_core
def test_tbone_example_ends_with_at_most_3_impulse_events_and_reports_its_contact():
    from crashrecon.engine import simulate

    spec = compile_case(load_case(EXAMPLES / "tbone-90deg-auto.yaml"))
    res = simulate(spec)
    assert res.status == "at_rest"
    assert 1 <= len(res.impacts) <= 3, [im["time"] for im in res.impacts]
    assert res.contacts, "the persisting contact is reported"
    for c in res.contacts:
        assert c["end"] >= c["start"] >= c["after_impulse_at"]
        assert c["normal_work"] >= 0 and c["friction_work"] >= -1e-6
    # the old procedure is still available and is the impulse train
    spec["contact"]["sustained"] = "secondary_impulses"
    old = simulate(spec)
    assert len(old.impacts) > 3 and not old.contacts
