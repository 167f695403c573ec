"""One interaction end to end (SPEC.md steps 1-9): words and gaze in, the robot acts.

- :mod:`.interfaces`: ``Frame``, ``Detection``, ``FrameSource``, ``Detector``, ``Confirmer``;
- :mod:`.recording`: the human side as an Aria recording gives it;
- :mod:`.gaze_window`, :mod:`.human_choice`, :mod:`.robot_choice`, :mod:`.confirm`: the per-target stages;
- :mod:`.cell`: the robot side (scene, camera frame, executor);
- :mod:`.pipeline`: :class:`Interaction`, the stages in order, each timed;
- :mod:`.outcome`: what happened, and the first failure in words a user understands;
- :mod:`.episode`: the episode folder, written atomically.

It never imports ``famhri_rt.sim``: the simulation implements these interfaces.
"""

from .cell import ExecutorCell
from .interfaces import Confirmer, Detection, Detector, Frame, FrameSource
from .outcome import InteractionOutcome, Stage, TargetReport
from .pipeline import Interaction
from .recording import Recording, load_recording

__all__ = ["ExecutorCell", "Confirmer", "Detection", "Detector", "Frame", "FrameSource", "InteractionOutcome",
           "Stage", "TargetReport", "Interaction", "Recording", "load_recording"]
