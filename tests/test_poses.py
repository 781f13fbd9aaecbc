"""Skeleton forward kinematics and pose keyframes: the one source of drawn and hit shapes."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from game.sim.fighters import FighterDef
from game.sim.poses import PhaseFrames, Pose, PoseKey, load_pose_library, sample
from game.sim.skeleton import JOINTS, forward_kinematics
from game.sim.tables import AssetError


def key(at: int | str, **rotations: tuple[float, float, float]) -> PoseKey:
    return PoseKey(at, (0.0, 0.0, 0.0), tuple(rotations.items()))


def test_rest_pose_hangs_limbs_straight_down(roster: dict[str, FighterDef]) -> None:
    s = roster["kiko"].skeleton
    joints = forward_kinematics(s, {})
    shoulder, fist = joints["upper_arm_r"].translation, joints["fist_r"].translation
    assert fist[0] == pytest.approx(shoulder[0]) and fist[2] == pytest.approx(shoulder[2])
    assert fist[1] < shoulder[1]
    assert joints["head"].translation[1] == pytest.approx(
        s.offsets["hips"][1] + s.offsets["head"][1]
    )


def test_rotation_conventions(roster: dict[str, FighterDef]) -> None:
    """-90 about x points a hanging limb straight forward; +x leans the torso forward;
    +y twists the right shoulder forward."""
    s = roster["kiko"].skeleton
    forward = forward_kinematics(s, {"upper_arm_r": (-90.0, 0.0, 0.0)})
    shoulder, fist = forward["upper_arm_r"].translation, forward["fist_r"].translation
    assert fist[2] - shoulder[2] == pytest.approx(
        -s.offsets["lower_arm_r"][1] - s.offsets["fist_r"][1]
    )
    assert fist[1] == pytest.approx(shoulder[1])
    lean = forward_kinematics(s, {"torso": (30.0, 0.0, 0.0)})
    assert lean["head"].translation[2] > 0.1
    twist = forward_kinematics(s, {"torso": (0.0, 30.0, 0.0)})
    assert twist["upper_arm_r"].translation[2] > 0.05


def test_sampling_eases_between_keys_and_loops() -> None:
    pose = Pose("p", (key(0, torso=(0.0, 0.0, 0.0)), key(10, torso=(10.0, 0.0, 0.0))), 0)
    assert sample(pose, 0.0)[0]["torso"][0] == 0.0
    assert sample(pose, 5.0)[0]["torso"][0] == pytest.approx(5.0)  # smoothstep midpoint
    assert sample(pose, 2.5)[0]["torso"][0] == pytest.approx(10 * (0.25**2 * (3 - 0.5)))
    assert sample(pose, 99.0)[0]["torso"][0] == 10.0  # holds the last key
    # Between ticks (the renderer's alpha) lies between the two ticks' values.
    a, b, mid = (sample(pose, f)[0]["torso"][0] for f in (3.0, 4.0, 3.5))
    assert a < mid < b
    looping = Pose("l", (key(0, torso=(0.0, 0.0, 0.0)), key(10, torso=(10.0, 0.0, 0.0))), 20)
    assert sample(looping, 25.0)[0]["torso"][0] == pytest.approx(5.0)
    assert sample(looping, 15.0)[0]["torso"][0] == pytest.approx(5.0)  # eases back round


def test_phase_keys_follow_frame_data() -> None:
    pose = Pose("attack", (key(0, torso=(0.0, 0.0, 0.0)), key("active", torso=(20.0, 0.0, 0.0))))
    early = PhaseFrames(startup=3, active=4, active_end=5, end=12)
    late = PhaseFrames(startup=9, active=10, active_end=12, end=20)
    assert sample(pose, 4.0, early)[0]["torso"][0] == pytest.approx(20.0)
    assert sample(pose, 4.0, late)[0]["torso"][0] < 20.0


def test_every_attack_sphere_sits_on_its_limb(roster: dict[str, FighterDef]) -> None:
    for fighter in roster.values():
        for move in fighter.attacks:
            for box in move.attack.hitboxes:
                for frame, center in zip(
                    range(box.first_frame, box.last_frame + 1), box.centers, strict=True
                ):
                    joint = fighter.joints(move.name, float(frame))[box.joint]
                    expected = joint.apply(box.offset)
                    assert math.dist(center, expected) < 1e-9


def test_unknown_joint_in_a_pose_file_names_file_and_field(tmp_path: Path) -> None:
    path = tmp_path / "poses.toml"
    path.write_text("[idle]\n[[idle.keys]]\nat = 0\nelbow = [1.0, 0.0, 0.0]\n", encoding="utf-8")
    with pytest.raises(AssetError) as info:
        load_pose_library(path)
    message = str(info.value)
    assert str(path) in message and "idle.keys[0].elbow" in message and "\n" not in message


def test_every_joint_is_named_once() -> None:
    assert len(set(JOINTS)) == len(JOINTS) == 16
