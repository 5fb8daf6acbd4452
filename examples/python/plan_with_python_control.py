"""Plan a manoeuvre with python-control's flatsys, fly it with the book's §4.4 tracker.

The flat system of §4.2 (auv.control.flat_system) is planned with
control.flatsys.point_to_point: from cruising at 1 m/s to cruising 10 m ahead, 2 m to
starboard and 1 m deeper, in 10 s. auv.simulate then tracks the plan with dynamic feedback
linearization (eqs. 4.20-4.34) on the nonlinear kinematics, from a start 0.4 m off the plan.

Usage: python plan_with_python_control.py [OUT_DIR]   (needs auv[control], auv[plot] for the PNG)
"""

import sys
from pathlib import Path

import auv
import auv.control
import control.flatsys as fs
import numpy as np

T = 10.0
x0, u0 = auv.control.flat_state([0, 0, 2, 0, 0, 0], [1, 0, 0, 0])
xf, uf = auv.control.flat_state([10, 2, 3, 0, 0, 0], [1, 0, 0, 0])
plan = fs.point_to_point(auv.control.flat_system(), T, x0, u0, xf, uf, basis=fs.BezierFamily(6, T))

scenario = auv.Scenario.builtin("book-4.4").to_dict()
scenario["time"]["end"] = T
scenario["initial"] = {"q": [0.3, -0.2, 2.2, 0.0, 0.05, 0.1]}
result = auv.simulate(scenario, reference=auv.control.flat_reference(plan))

error = np.linalg.norm(result.q_error, axis=1)
print(f"planned end: {result.q_ref[-1].round(6)}")
print(f"flown end:   {result.q[-1].round(6)}")
print(f"|q - q_d|: {error[0]:.3f} at t = 0, {error[-1]:.2e} at t = {T:g} s")

if len(sys.argv) > 1:
    out = Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    fig = result.plot("path_3d")
    fig.savefig(out / "python_control_plan.png", dpi=120)
    print(f"wrote {out / 'python_control_plan.png'}")
