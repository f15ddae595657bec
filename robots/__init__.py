"""URDF/SRDF loading, the robot library (yumi, panda) and kinematics.

Re-exported here: the model, the loaders and the load error. Kinematics (pinocchio) lives in
`rdsl.robots.kinematics` and is imported only by those who need it.
"""

from rdsl.robots.errors import RobotLoadError
from rdsl.robots.library import ROBOT_NAMES, load_robot, load_robot_files
from rdsl.robots.model import EndEffector, Group, Joint, RobotModel, VirtualJoint

__all__ = [
    "ROBOT_NAMES",
    "EndEffector",
    "Group",
    "Joint",
    "RobotLoadError",
    "RobotModel",
    "VirtualJoint",
    "load_robot",
    "load_robot_files",
]
