"""Replay of an episode: its interaction run again from its inputs, recorded answers and start state.

- :func:`replay` (:mod:`.run`): the composition root; returns a :class:`ReplayResult`
  saying whether the same referred objects, plan and outcome came out;
- :mod:`.episode_files`: what is read of the episode folder (:class:`EpisodeError` when it cannot be);
- :mod:`.answers`: the agents' recorded answers, matched exactly, else by agent and attempt order;
- :mod:`.confirmer`: the recorded confirmation answers, in order;
- :mod:`.compare`: the comparisons and their tolerance (5 mm);
- :mod:`.rerun_recording`: a Rerun recording of the replay (``rerun-sdk``, the ``viz`` extra).
"""

from .compare import TOL_M, compare
from .episode_files import EpisodeError, EpisodeFiles, load_episode
from .run import ReplayResult, replay

__all__ = ["TOL_M", "compare", "EpisodeError", "EpisodeFiles", "load_episode", "ReplayResult", "replay"]
