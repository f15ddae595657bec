"""URDF/SRDF loading, the robot library (yumi, panda) and kinematics."""
