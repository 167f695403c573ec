"""The executor: verified plans become motion in a fixed-rate control loop.

Per tick (:mod:`.controller`): Ruckig Cartesian reference -> proxy distances
(python-fcl) -> OSQP diff-IK with velocity dampers -> joint jerk filter ->
safety monitors -> joint command. Per step (:mod:`.executor`): skills compile
the primitive into segments against the newest perceived scene, and each
segment runs to completion or to a fault, which triggers the safe stop.
"""
