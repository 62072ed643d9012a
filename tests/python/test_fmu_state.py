"""Get/Set/Serialize/DeSerialize FMU state: bit-identical continuation, in and across processes,
and refusal of damaged blobs."""

from __future__ import annotations

import ctypes
import json
import struct
import subprocess
import sys
import textwrap
import zlib

import pytest
from conftest import LOADED, OUTPUTS, REPO, bits, run_steps
from fmpy.fmi1 import FMICallException

N1, N2 = 700, 900  # steps before and after the snapshot


def test_get_set_state_round_trip_is_bit_identical(make_plant):
    plant, _ = make_plant(LOADED)
    run_steps(plant, 0, N1)
    at_snapshot = plant.get(*OUTPUTS)
    state = plant.get_state()
    first = run_steps(plant, N1, N2)
    plant.set_state(state)
    assert bits(plant.get(*OUTPUTS)) == bits(at_snapshot)
    plant.time = N1 * 1e-4
    again = run_steps(plant, N1, N2)
    assert [bits(r) for r in again] == [bits(r) for r in first]
    # The state can be reused, then freed.
    plant.set_state(state)
    assert bits(plant.get(*OUTPUTS)) == bits(at_snapshot)
    plant.free_state(state)


def test_get_state_twice_overwrites_an_existing_state(make_plant):
    plant, _ = make_plant(LOADED)
    state = plant.get_state()
    run_steps(plant, 0, 10)
    after10 = plant.get(*OUTPUTS)
    plant.slave.fmi2GetFMUstate(plant.slave.component, ctypes.byref(state))  # reuse
    run_steps(plant, 10, 10)
    plant.set_state(state)
    assert bits(plant.get(*OUTPUTS)) == bits(after10)
    plant.free_state(state)


def test_serialize_round_trip_is_bit_identical(make_plant):
    plant, _ = make_plant(LOADED)
    run_steps(plant, 0, N1)
    blob = plant.serialize()
    assert blob == plant.serialize(), "serializing the same state twice must give the same bytes"
    assert blob[:8] == b"HPFMUST\0"
    first = run_steps(plant, N1, N2)
    plant.deserialize(blob)
    plant.time = N1 * 1e-4
    again = run_steps(plant, N1, N2)
    assert [bits(r) for r in again] == [bits(r) for r in first]


def test_deserialize_into_a_fresh_instance_continues_identically(make_plant):
    plant, _ = make_plant(LOADED)
    run_steps(plant, 0, N1)
    blob = plant.serialize()
    first = run_steps(plant, N1, N2)
    fresh, _ = make_plant(initialize=False, instance_name="fresh")  # only instantiated
    fresh.deserialize(blob)
    fresh.time = N1 * 1e-4
    again = run_steps(fresh, N1, N2)
    assert [bits(r) for r in again] == [bits(r) for r in first]


CHILD = textwrap.dedent(
    """
    import json, sys
    sys.path.insert(0, {tests!r}); sys.path.insert(0, {python!r})
    from conftest import LOADED, OUTPUTS, bits, run_steps
    from hydro_pismc.fmu import Fmu
    mode, path, n1, n2 = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    with Fmu({fmu!r}, instance_name=mode) as plant:
        if mode == "save":
            plant.initialize(LOADED)
            run_steps(plant, 0, n1)
            open(path, "wb").write(plant.serialize())
        elif mode == "restore":
            plant.deserialize(open(path, "rb").read())
            plant.time = n1 * 1e-4
            rows = run_steps(plant, n1, n2)
            print(json.dumps([bits(r) for r in rows]))
        else:
            plant.initialize(LOADED)
            rows = run_steps(plant, 0, n1 + n2)[n1:]
            print(json.dumps([bits(r) for r in rows]))
    """
)


def test_serialized_state_restores_in_another_process(plant_dir, tmp_path, make_plant):
    script = tmp_path / "child.py"
    script.write_text(CHILD.format(tests=str(REPO / "tests" / "python"), python=str(REPO / "python"), fmu=str(plant_dir)))
    blob = tmp_path / "state.bin"

    def child(mode):
        proc = subprocess.run(
            [sys.executable, str(script), mode, str(blob), str(N1), str(N2)], capture_output=True, text=True, timeout=120
        )
        assert proc.returncode == 0, proc.stderr
        return proc.stdout

    child("save")
    assert blob.stat().st_size > 100
    restored = json.loads(child("restore"))
    uninterrupted = json.loads(child("straight"))
    assert len(restored) == N2
    assert restored == uninterrupted
    # ... and to this process's own uninterrupted run.
    here, _ = make_plant(LOADED)
    assert [bits(r) for r in run_steps(here, 0, N1 + N2)[N1:]] == restored


def _recrc(blob: bytes) -> bytes:
    body = blob[:-4]
    return body + struct.pack("<I", zlib.crc32(body))


def _damaged(blob: bytes) -> dict[str, bytes]:
    flip = lambda b, i: b[:i] + bytes([b[i] ^ 0x01]) + b[i + 1 :]  # noqa: E731
    guid_at = 8 + 4 + 2
    cases = {
        "empty-ish (1 byte)": blob[:1],
        "truncated header": blob[:10],
        "truncated half": blob[: len(blob) // 2],
        "truncated last byte": blob[:-1],
        "trailing byte": blob + b"\0",
        "flipped magic": flip(blob, 0),
        "flipped version": flip(blob, 8),
        "flipped guid": flip(blob, guid_at + 3),
        "flipped payload": flip(blob, len(blob) // 2),
        "flipped checksum": flip(blob, len(blob) - 1),
        # Checksum recomputed: the layer's own checks must still refuse these.
        "future version, valid crc": _recrc(blob[:8] + struct.pack("<I", 99) + blob[12:]),
        "foreign guid, valid crc": _recrc(flip(blob, guid_at + 3)),
        "payload length lie, valid crc": _recrc(
            blob[: guid_at + blob[12] + 0] + struct.pack("<Q", 5) + blob[guid_at + blob[12] + 8 :]
        ),
    }
    return cases


def test_damaged_blobs_are_refused_and_the_instance_keeps_working(make_plant):
    plant, messages = make_plant(LOADED)
    twin, _ = make_plant(LOADED, instance_name="twin")
    run_steps(plant, 0, 200)
    run_steps(twin, 0, 200)
    blob = plant.serialize()
    for what, bad in _damaged(blob).items():
        before = len(messages.texts(status=3))
        with pytest.raises(FMICallException):
            plant.deserialize(bad)
        assert len(messages.texts(status=3)) > before, f"{what}: no error logged"
        assert "fmi2DeSerializeFMUstate" in messages.texts(status=3)[-1], what
    # Nothing changed: the instance continues exactly like its undisturbed twin.
    assert bits(plant.get(*OUTPUTS)) == bits(twin.get(*OUTPUTS))
    assert [bits(r) for r in run_steps(plant, 200, 100)] == [bits(r) for r in run_steps(twin, 200, 100)]


def test_altered_value_with_valid_checksum_is_refused(make_plant):
    """A blob whose checksum is right but whose payload value is out of range (payload = 20 kg)."""
    plant, messages = make_plant({**LOADED, "payload": 7.25})
    blob = plant.serialize()
    needle = struct.pack("<d", 7.25)
    assert blob.count(needle) == 1, "cannot locate the payload in the blob (format changed?)"
    tampered = _recrc(blob.replace(needle, struct.pack("<d", 20.0)))
    with pytest.raises(FMICallException):
        plant.deserialize(tampered)
    assert any("payload" in t for t in messages.texts(status=3))
    # A NaN smuggled in the same way is refused too.
    with pytest.raises(FMICallException):
        plant.deserialize(_recrc(blob.replace(needle, struct.pack("<d", float("nan")))))
    assert plant.get1("payload") == 7.25
    plant.step(1e-4)


def test_serialize_refuses_a_too_small_buffer(make_plant):
    plant, _ = make_plant(LOADED)
    state = plant.get_state()
    size = ctypes.c_size_t()
    plant.slave.fmi2SerializedFMUstateSize(plant.slave.component, state, ctypes.byref(size))
    buf = ctypes.create_string_buffer(size.value)
    with pytest.raises(FMICallException):
        plant.slave.fmi2SerializeFMUstate(plant.slave.component, state, buf, size.value - 1)
    plant.free_state(state)


def test_a_real_foreign_blob_is_refused(make_plant, tmp_path):
    """A state serialized by the other FMU of this project (same format, other GUID)."""
    controller = REPO / "dist" / "PismcController.fmu"
    if not controller.is_file():
        pytest.skip("dist/PismcController.fmu not packaged")
    from hydro_pismc.fmu import Fmu

    with Fmu(controller, instance_name="ctl", logger=lambda *a: None) as ctl:
        ctl.initialize()
        foreign = ctl.serialize()
    assert foreign[:8] == b"HPFMUST\0"
    plant, messages = make_plant(LOADED)
    twin, _ = make_plant(LOADED, instance_name="twin")
    with pytest.raises(FMICallException):
        plant.deserialize(foreign)
    assert any("another model" in t or "GUID" in t for t in messages.texts(status=3)), messages
    assert [bits(r) for r in run_steps(plant, 0, 50)] == [bits(r) for r in run_steps(twin, 0, 50)]
