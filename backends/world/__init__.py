"""The trace model's geometric world (docs/language.md B5): objects as boxes, grasping, contact.

- `objects`: `WorldObject` (an object's shape, size and pose, SI), its bounding box, whether a
  point lies in it, and which object a closing gripper grasps (`grasp_target`);
- `contact`: where a straight TCP path first touches an object (`first_contact`).

Every object is treated as its bounding box (a cylinder of radius r and height h: a
2r x 2r x h box in its own frame), for contact and for grasping alike.
"""
