"""FMU state snapshots, serialization, independent instances and fmi2Reset, through FMPy's FMU2Slave."""

import subprocess
import sys
import textwrap

from asst_fmu import drive
from asst_oracle import SCENARIOS, paper_start_values

H = 1e-3
SC = SCENARIOS["figure7"]


def step_range(inst, i0, i1, sc=SC, orders=2):
    """Steps i0..i1-1 of the 1 ms run of a scenario; the outputs after each step."""
    out = []
    for i in range(i0, i1):
        t = i * H
        inst.set_inputs(sc.loading.derivatives(t), orders)
        inst.step(t, H)
        out.append(inst.outputs())
    return out


def started(model, name, sc=SC):
    inst = model.instance(name)
    inst.start(paper_start_values(sc), 0.0, sc.t_end, sc.loading.derivatives(0.0))
    return inst


def test_get_set_fmu_state_reproduces_the_run_bit_for_bit(model):
    inst = started(model, "a")
    try:
        step_range(inst, 0, 1234)
        snap = inst.fmu.getFMUState()
        first = step_range(inst, 1234, 2500)
        inst.fmu.setFMUState(snap)
        second = step_range(inst, 1234, 2500)
        assert first == second
        # Once more after the run went further: the snapshot is a copy, not a view.
        inst.fmu.setFMUState(snap)
        assert step_range(inst, 1234, 2500) == first
        inst.fmu.freeFMUState(snap)
    finally:
        inst.free()


def test_serialized_state_continues_identically_in_a_fresh_instance(model):
    a = started(model, "a")
    b = started(model, "b")
    try:
        step_range(a, 0, 1777)
        snap = a.fmu.getFMUState()
        data = a.fmu.serializeFMUstate(snap)
        a.fmu.freeFMUState(snap)
        assert isinstance(data, (bytes, bytearray)) and len(data) > 0
        ref = step_range(a, 1777, 3000)
        # b is a fresh instance that has only been initialized; the bytes carry everything.
        state_b = b.fmu.deSerializeFMUstate(data)
        b.fmu.setFMUState(state_b)
        b.fmu.freeFMUState(state_b)
        assert step_range(b, 1777, 3000) == ref
    finally:
        a.free()
        b.free()


def test_serialized_state_continues_identically_in_another_process(model, tmp_path):
    a = started(model, "a")
    try:
        step_range(a, 0, 2222)
        snap = a.fmu.getFMUState()
        (tmp_path / "state.bin").write_bytes(bytes(a.fmu.serializeFMUstate(snap)))
        a.fmu.freeFMUState(snap)
        ref = step_range(a, 2222, 2600)
    finally:
        a.free()
    script = textwrap.dedent(
        f"""
        import json
        from asst_fmu import Model
        from asst_oracle import SCENARIOS, paper_start_values
        sc = SCENARIOS["figure7"]
        m = Model({model.path!r}, {model.unzipdir!r})
        inst = m.instance("other")
        inst.start(paper_start_values(sc), 0.0, sc.t_end, sc.loading.derivatives(0.0))
        s = inst.fmu.deSerializeFMUstate(open({str(tmp_path / 'state.bin')!r}, "rb").read())
        inst.fmu.setFMUState(s)
        out = []
        for i in range(2222, 2600):
            t = i * 1e-3
            inst.set_inputs(sc.loading.derivatives(t), 2)
            inst.step(t, 1e-3)
            out.append(inst.outputs())
        inst.free()
        print(json.dumps([{{k: v.hex() if isinstance(v, float) else v for k, v in o.items()}} for o in out]))
        """
    )
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300, check=True)
    import json

    got = json.loads(r.stdout.strip().splitlines()[-1])
    want = [{k: v.hex() if isinstance(v, float) else v for k, v in o.items()} for o in ref]
    assert got == want


def test_two_instances_in_one_process_are_independent(model):
    """figure7 and figure9 stepped alternately equal each run alone."""
    sc9 = SCENARIOS["figure9"]
    alone7 = model.instance("alone7")
    alone9 = model.instance("alone9")
    try:
        r7 = drive(alone7, SC, H, t_end=2.0)
        r9 = drive(alone9, sc9, H, t_end=2.0)
    finally:
        alone7.free()
        alone9.free()
    a, b = started(model, "a"), started(model, "b", sc9)
    try:
        # Same library, two components: the FMU binary is loaded once.
        assert a.fmu.dll._handle == b.fmu.dll._handle
        for i in range(2000):
            t = i * H
            a.set_inputs(SC.loading.derivatives(t), 2)
            b.set_inputs(sc9.loading.derivatives(t), 2)
            a.step(t, H)
            b.step(t, H)
            oa, ob = a.outputs(), b.outputs()
            assert oa["dPhi"] == r7["dPhi"][i + 1] and oa["state"] == r7["state"][i + 1]
            assert ob["dPhi"] == r9["dPhi"][i + 1] and ob["state"] == r9["state"][i + 1]
    finally:
        a.free()
        b.free()
    # The two scenarios really differ, so the comparison can see a mix-up.
    assert max(abs(r7["dPhi"] - r9["dPhi"])) > 1e-3


def test_reset_equals_a_fresh_instance(model):
    fresh = model.instance("fresh")
    try:
        ref = drive(fresh, SC, H, t_end=1.5)
    finally:
        fresh.free()
    inst = model.instance("reused")
    try:
        # Run another scenario with other parameters, then reset.
        drive(inst, SCENARIOS["figure9"], H, t_end=0.7)
        inst.fmu.reset()
        again = drive(inst, SC, H, t_end=1.5)
    finally:
        inst.free()
    for k in ref:
        assert list(ref[k]) == list(again[k]), k

