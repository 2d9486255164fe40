"""Tangent: an ATACOM safety filter for robot policies.

Put it after your policy: load a robot (with its sphere cover), a constraint set (from
``tangent scene``, :func:`run_scene`, :func:`run_pipeline` or built here) and a filter config, then
call :meth:`Filter.step` at the control rate, or hand chunks to a :class:`PolicyRunner`::

    import numpy as np, tangent
    f = tangent.Filter("data/robots/fr3/fr3.yaml", "data/replay/fr3_tabletop.yaml",
                       config="data/filters/pick_fr3.yaml")
    dq_safe, status = f.step(q, dq_policy, now=t)

Arrays are float64 numpy arrays (lists of numbers are converted); other dtypes, wrong shapes,
non-contiguous arrays and NaN raise TypeError/ValueError naming the argument. Bad files raise
:class:`tangent.Error` (a ValueError) with every problem as ``file:line:column: key: message``.
"""

from ._tangent import (  # noqa: F401
    Box,
    BoxSource,
    Camera,
    CartesianPolicy,
    ConstraintSet,
    Error,
    Filter,
    FilterStatus,
    FilterStep,
    HandEyeResult,
    LinkSpheres,
    ObjectRole,
    PipelineOptions,
    Plane,
    PolicyRunner,
    RobotModel,
    RunnerStep,
    SceneObject,
    SceneResult,
    SphereCover,
    SubmitResult,
    Workspace,
    __version__,
    run_pipeline,
    run_scene,
    solve_hand_eye,
)

__all__ = [
    "Box", "BoxSource", "Camera", "CartesianPolicy", "ConstraintSet", "Error", "Filter", "FilterStatus",
    "FilterStep", "HandEyeResult", "LinkSpheres", "ObjectRole", "PipelineOptions", "Plane", "PolicyRunner",
    "RobotModel", "RunnerStep", "SceneObject", "SceneResult", "SphereCover", "SubmitResult", "Workspace",
    "run_pipeline", "run_scene", "solve_hand_eye",
]
