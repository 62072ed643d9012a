"""Get/Set/Serialize/DeSerialize FMU state: bit-identical continuation, in and across processes,
and refusal of damaged blobs."""

from __future__ import annotations

import ctypes
import json
import math
import struct
import subprocess
import sys
import textwrap
import zlib

import pytest
from conftest import LOADED, OUTPUTS, PLANT_FMU, REPO, Messages, bits, run_steps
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
        # Only the version check can refuse this one: everything else is intact.
        "older version, valid crc": _recrc(blob[:8] + struct.pack("<I", struct.unpack_from("<I", blob, 8)[0] - 1) + blob[12:]),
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


# -- the controller, and the closed-loop pair --------------------------------------------------

CONTROLLER = REPO / "dist" / "PismcController.fmu"
PLANT_STATE = [f"{b}[{i}]" for b in ("theta_m", "omega_m", "alpha_m") for i in (1, 2, 3)]
CONTROLLER_OUTPUTS = [f"{b}[{i}]" for b in ("u", "sigma", "theta_d", "e") for i in (1, 2, 3)]

PAIR_CHILD = textwrap.dedent(
    """
    import json, math, struct, sys
    sys.path.insert(0, {python!r})
    from hydro_pismc.fmu import Fmu
    PLANT_STATE = {plant_state!r}
    OUTPUTS = {outputs!r}
    CONTROLLER_OUTPUTS = {controller_outputs!r}
    H = 1e-4
    bits = lambda values: [struct.pack("<d", float(v)).hex() for v in values]
    what, mode, path, n1, n2 = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])

    def loop(plant, ctrl, k0, n):
        rows = []
        for k in range(k0, k0 + n):
            t = k * H
            if plant is None:  # the controller alone, on a synthetic measurement
                x = [0.2 * math.sin(3 * t + i) for i in range(9)]
            else:
                x = plant.get(*PLANT_STATE)
            ctrl.set(dict(zip(PLANT_STATE, x)))
            ctrl.step(H, t)
            row = ctrl.get(*CONTROLLER_OUTPUTS)
            if plant is not None:
                plant.set({{"u[1]": row[0], "u[2]": row[1], "u[3]": row[2]}})
                plant.step(H, t)
                row += plant.get(*OUTPUTS)
            rows.append(bits(row))
        return rows

    with Fmu({plant!r}, instance_name="plant") as plant, Fmu({controller!r}, instance_name="ctl") as ctrl:
        plant = plant if what == "pair" else None
        if mode == "restore":
            blobs = json.load(open(path))
            ctrl.deserialize(bytes.fromhex(blobs["controller"]))
            ctrl.time = n1 * H
            if plant is not None:
                plant.deserialize(bytes.fromhex(blobs["plant"]))
                plant.time = n1 * H
            print(json.dumps(loop(plant, ctrl, n1, n2)))
        else:
            if plant is not None:
                plant.initialize({{"payload": 10.0}})
            ctrl.initialize()
            if mode == "save":
                loop(plant, ctrl, 0, n1)
                blobs = {{"controller": ctrl.serialize().hex()}}
                if plant is not None:
                    blobs["plant"] = plant.serialize().hex()
                json.dump(blobs, open(path, "w"))
            else:
                print(json.dumps(loop(plant, ctrl, 0, n1 + n2)[n1:]))
    """
)


@pytest.mark.parametrize("what", ["controller", "pair"])
def test_controller_and_closed_loop_restore_in_another_process(plant_dir, tmp_path, what):
    """Serialize mid-run (the controller alone, or the plant and the controller of a closed loop)
    in one process, restore in a fresh one, continue: bit-identical to the uninterrupted run."""
    if not CONTROLLER.is_file():
        pytest.fail(f"{CONTROLLER} does not exist: package the FMUs first")
    script = tmp_path / "child.py"
    script.write_text(
        PAIR_CHILD.format(
            python=str(REPO / "python"),
            plant_state=PLANT_STATE,
            outputs=OUTPUTS,
            controller_outputs=CONTROLLER_OUTPUTS,
            plant=str(plant_dir),
            controller=str(CONTROLLER),
        )
    )
    blobs = tmp_path / "blobs.json"

    def child(mode):
        proc = subprocess.run(
            [sys.executable, str(script), what, mode, str(blobs), str(N1), str(N2)], capture_output=True, text=True, timeout=300
        )
        assert proc.returncode == 0, proc.stderr
        return proc.stdout

    child("save")
    restored = json.loads(child("restore"))
    uninterrupted = json.loads(child("straight"))
    assert len(restored) == N2
    assert restored == uninterrupted


def test_damaged_controller_blobs_are_refused_and_the_instance_keeps_working(tmp_path):
    """The controller refuses every damaged blob (bit flips, truncation, an older or future
    format version with a valid checksum, a foreign GUID) and the plant's blob, with fmi2Error
    and a message, and continues exactly like an undisturbed twin."""
    if not CONTROLLER.is_file():
        pytest.fail(f"{CONTROLLER} does not exist: package the FMUs first")
    from hydro_pismc.fmu import Fmu

    def drive(ctl, k0, n):
        rows = []
        for k in range(k0, k0 + n):
            ctl.set({"theta_m[2]": 0.3 * math.sin(7e-4 * k), "omega_m[1]": 0.1})
            ctl.step(1e-4, k * 1e-4)
            rows.append(bits(ctl.get(*CONTROLLER_OUTPUTS)))
        return rows

    messages = Messages()
    with Fmu(CONTROLLER, instance_name="ctl", logger=messages) as ctl, Fmu(CONTROLLER, instance_name="twin", logger=lambda *a: None) as twin, Fmu(
        PLANT_FMU, instance_name="plant", logger=lambda *a: None
    ) as plant:
        ctl.initialize()
        twin.initialize()
        plant.initialize()
        drive(ctl, 0, 200)
        drive(twin, 0, 200)
        blob = ctl.serialize()
        cases = _damaged(blob)
        cases["the plant's blob"] = plant.serialize()
        for what, bad in cases.items():
            before = len(messages.texts(status=3))
            with pytest.raises(FMICallException):
                ctl.deserialize(bad)
            new = messages.texts(status=3)[before:]
            assert new and "fmi2DeSerializeFMUstate" in new[-1], what
            if "version, valid crc" in what:
                assert any("version" in t for t in new), (what, new)
            if what == "the plant's blob":
                assert any("another model" in t for t in new), new
        assert drive(ctl, 200, 100) == drive(twin, 200, 100)
