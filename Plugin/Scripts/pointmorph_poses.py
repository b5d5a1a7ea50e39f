"""Poses made by code, for the main job (render_morph.py) and the tests: the SMPL man of
Data/human_man.obj (T-pose, metres, y up, facing +z, +x the figure's left) raising his left arm.

The arm turns about the shoulder joint (an axis along z, the front-back direction) by an angle that
each vertex takes in proportion to a smooth skinning weight: 1 on the arm, 0 on the body, and a C1
blend across the shoulder and the top of the armpit. Blending the angle (not the rotated positions,
as linear blend skinning does) keeps the blend region from collapsing, so the target is a plausible
pose with the arm's length kept: a fair target for a morph that should keep lengths where a linear
blend of positions shortens the arm to cos(45 deg) = 0.71 of its length at t = 0.5.

Only numpy is needed for the pose; posed_polydata() makes a VTK copy.
"""
import numpy as np

# The pivot of the left shoulder, read off the mesh: the arm (y = 1.38 .. 1.49, z = -0.08 .. 0.03
# at x = 0.25 .. 0.3) meets the torso at x = 0.20, where the armpit starts at y = 1.33 and the top of
# the shoulder is at y = 1.50. The pivot sits in the upper part of the joint (y = 1.47, not the arm's
# axis at 1.43), as the humerus head does: the top of the shoulder, close to the pivot, is then
# compressed only to 0.71 of its length at 90 degrees, and the armpit, far below it, is stretched up
# to 1.9 times (as skin there is). With the pivot on the axis (1.43) and BLEND 0.08 triangles on the
# top of the shoulder shrank to 4% of their area (a fold).
SHOULDER = (0.22, 1.47, -0.024)
# Half-width of the blend along the arm (x = 0.11 .. 0.33); chosen with SHOULDER from a sweep of
# pivot (x 0.18 .. 0.22, y 1.43 .. 1.47) and half-width (0.08 .. 0.14) for the largest smallest
# triangle-area ratio (0.71; edge-length ratios 0.71 .. 1.94).
BLEND = 0.11
# The arm's weight fades to 0 below the armpit (y from 1.33 down to 1.15), so that the side of the
# torso and the hips, which reach x = 0.2 too, stay put.
ARMPIT = (1.15, 1.33)
# Raised to the vertical: the upper arm's inner side then stands at x = 0.20, clear of the head
# (half-width 0.097 at y = 1.65).
DEGREES = 90.0


def smoothstep(x):
    """0 below 0, 1 above 1, 3x^2 - 2x^3 between: C1 at both ends."""
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def arm_weights(points, shoulder=SHOULDER, blend=BLEND, armpit=ARMPIT):
    """Skinning weight of the left arm at each point (n x 3 array): 1 on the arm, 0 on the body."""
    p = np.asarray(points, dtype=np.float64)
    along = smoothstep((p[:, 0] - shoulder[0] + blend) / (2.0 * blend))
    above = smoothstep((p[:, 1] - armpit[0]) / (armpit[1] - armpit[0]))
    return along * above


def raise_left_arm(points, degrees=DEGREES, shoulder=SHOULDER):
    """The points with the left arm raised by `degrees` about the shoulder (positive: upwards)."""
    p = np.asarray(points, dtype=np.float64)
    angle = np.radians(degrees) * arm_weights(p, shoulder)
    c, s = np.cos(angle), np.sin(angle)
    d = p - np.asarray(shoulder)
    out = p.copy()
    out[:, 0] = shoulder[0] + c * d[:, 0] - s * d[:, 1]
    out[:, 1] = shoulder[1] + s * d[:, 0] + c * d[:, 1]
    return out


def posed_polydata(polydata, degrees=DEGREES):
    """A copy of a vtkPolyData of the SMPL man (same cells, same point order) with the arm raised."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkPolyData

    xyz = numpy_support.vtk_to_numpy(polydata.GetPoints().GetData())
    points = vtkPoints()
    points.SetDataTypeToDouble()
    points.SetData(numpy_support.numpy_to_vtk(raise_left_arm(xyz, degrees), deep=1))
    out = vtkPolyData()
    out.SetPoints(points)
    out.SetPolys(polydata.GetPolys())
    return out
