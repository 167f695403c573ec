"""Skills: each DSL primitive compiles to motion segments, as the primitive table says.

:func:`.compile.compile_step` turns one verified step, the symbolic state
before it and the current scene into :class:`.segment.Segment` objects (TCP
targets, gripper events, waits) for the control loop.
"""
