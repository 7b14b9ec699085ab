"""Errors of the grounding layer: percepts that cannot be taken as they came."""

from __future__ import annotations

from scenechat.reasoner import ScenechatError


class GroundingError(ScenechatError):
    """The root of grounding's errors."""


class FrameError(GroundingError, ValueError):
    """A malformed percept frame; the message names the frame, the field and what was expected."""


class RosExtraMissingError(GroundingError, LookupError):
    """ROS 2 percepts were asked for but the optional `ros` extra (Zenoh, rosbags) is absent."""


class MiddlewareError(GroundingError, OSError):
    """A Zenoh endpoint or a rosbag2 bag that cannot be used; the message names it."""


class RosNameError(GroundingError, ValueError):
    """A topic, node or namespace name ROS 2 would refuse; the message names it and the rule."""


class RclpyMissingError(GroundingError, LookupError):
    """`--middleware rclpy` was asked for but no ROS 2 client library (rclpy) is importable."""


class NoPerceptsYetError(GroundingError, LookupError):
    """No frame has come from a live source within the wait; names the topic and endpoint."""


class EditRefusedError(GroundingError, ValueError):
    """A demo-table edit that would leave two boxes inside each other; nothing was changed."""
