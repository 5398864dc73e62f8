"""A run's scene as the bytes of ``visualization_msgs/MarkerArray`` messages, one per frame, for
the simulator's ``rig/scene`` topic.

Every frame of a scene has the same markers; only the outlines' poses and the links' ends move.
So one frame is built and encoded once, with slot values (:func:`msgs_py.cdr.slot_values`) where
those numbers go, and each frame is that template with its own numbers written in: a copy of
bytes and one numpy assignment, where building and encoding a message object per frame took
~1.8 ms (at the scene's 1 kHz, more than real time: a 60 s record spent ~110 s encoding its
frames before the test could start). No ROS runtime here.
"""
from __future__ import annotations

import numpy as np

from msgs_py import interfaces
from msgs_py.cdr import Restampable, make, slot_values
from msgs_py.messages import marker_array, pitch_quaternion
from sim_nodes.solver.scene import Scene, link_ends, markers, outline_poses

# frames whose numbers are worked out at a time (a 60 s record has 60 000 frames of ~200
# numbers: all at once would hold ~100 MB)
CHUNK_FRAMES = 500


def frame_numbers(scene: Scene, frames) -> np.ndarray:
    """(F, 4 x markers): the numbers of ``frames`` that move, in the order of the slots of
    :class:`SceneFrames`: each outline's position x, z and orientation y, w (the pose's
    quaternion), then each link's ends x1, z1, x2, z2."""
    poses = outline_poses(scene, frames)
    qy, qw = pitch_quaternion(poses[:, :, 2])
    outlines = np.stack((poses[:, :, 0], poses[:, :, 1], qy, qw), axis=-1)
    links = link_ends(scene, frames)
    return np.concatenate((outlines.reshape(len(outlines), -1), links.reshape(len(links), -1)),
                          axis=1)


class SceneFrames:
    """The MarkerArray bytes of each frame of ``scene`` (``at``), from one template."""

    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self.sample_index = scene.sample_index
        n_outlines, n_links = len(scene.outlines), len(scene.links)
        shapes = markers(scene, 0)
        # the template: frame 0's markers with a slot value in every number that moves; a
        # pitch's quaternion comes from marker_array, so its slots are the quaternions of
        # pitches no two outlines share (Restampable checks that each is found once)
        place = slot_values(2 * n_outlines + 4 * n_links)
        pitch = 1.0 + (np.arange(n_outlines) + np.pi) / 4096.0
        qy, qw = pitch_quaternion(pitch)
        for k in range(n_outlines):
            shapes[k] = {**shapes[k], "pose": (place[2 * k], place[2 * k + 1], pitch[k])}
        links = place[2 * n_outlines:].reshape(n_links, 2, 2)
        for k in range(n_links):
            shapes[n_outlines + k] = {**shapes[n_outlines + k], "points": links[k]}
        slots = np.concatenate((np.stack((place[:2 * n_outlines:2], place[1:2 * n_outlines:2],
                                          qy, qw), axis=-1).ravel(), links.ravel()))
        self._template = Restampable(lambda stamp_ns: marker_array(make, stamp_ns, shapes),
                                     interfaces.MARKER_ARRAY, len(shapes), slots)
        self._first, self._numbers = 0, np.empty((0, slots.size))

    def __len__(self) -> int:
        return len(self.sample_index)

    def at(self, frame: int, stamp_ns: int) -> bytes:
        """Frame ``frame``'s message bytes, its headers stamped ``stamp_ns``."""
        if not self._first <= frame < self._first + len(self._numbers):
            self._first = frame
            self._numbers = frame_numbers(self.scene, slice(frame, frame + CHUNK_FRAMES))
        return self._template.at(stamp_ns, self._numbers[frame - self._first])
