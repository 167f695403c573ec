"""Run an episode's interaction again and compare: the composition root of ``famhri replay``.

Like :mod:`famhri_rt.trial`, this puts the simulation and the pipeline
together, but every input comes from the episode (:mod:`.episode_files`):

1. the world: ``build_world(scenario, seed)``, then the stored start state
   (``mj_setState`` + ``mj_forward``, :func:`famhri_rt.sim_state.restore`);
2. the human side: the recording in ``inputs/`` through the real readers; the
   glasses frames rendered from the world at the start state through
   :class:`~famhri_rt.sim.user.frames.SimFrameSource` (the trajectory from
   the recording, the camera from the user file's ``T_device_rgb``), so no
   PNG of the episode is read;
3. the agents: their recorded answers (:class:`.answers.EpisodeAnswers`);
   the confirmations: the recorded answers in order
   (:class:`.confirmer.RecordedConfirmer`);
4. the robot: an inline :class:`~famhri_rt.interaction.ExecutorCell` over the
   world (simulated time, not paced);
5. the outcome judged as ``famhri interact`` judges it (the expectations
   stored, else the looks), and compared with ``outcome.json``
   (:mod:`.compare`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, get_args

from famhri_rt.effects import Effect, EffectKind

from .answers import EpisodeAnswers
from .compare import TOL_M, compare
from .confirmer import RecordedConfirmer
from .episode_files import EpisodeError, EpisodeFiles, load_episode


@dataclass
class ReplayResult:
    """A replay: the episode, the comparison, the trial result, and what the Rerun writer needs."""

    episode: EpisodeFiles
    comparison: dict[str, Any]
    result: Any  # famhri_rt.trial.TrialResult
    answers: EpisodeAnswers
    confirmer: RecordedConfirmer
    world: Any = field(repr=False)
    frames: Any = field(repr=False)  # the SimFrameSource (closed by close())
    detector: Any = field(repr=False)
    cell: Any = field(repr=False)
    recording: Any = field(repr=False)
    notes: list[str] = field(default_factory=list)

    @property
    def same(self) -> bool:
        """Same referred objects, plan and outcome."""
        return bool(self.comparison["same"])

    def to_json(self) -> dict[str, Any]:
        """The ``famhri replay --json`` object."""
        return {"episode": str(self.episode.folder), **self.comparison,
                "agents": [m.to_json() for m in self.answers.matches],
                "confirmations_asked": self.confirmer.asked, "notes": self.notes}

    def close(self) -> None:
        """Free the renderer's contexts."""
        self.frames.close()


def _effects(user: dict[str, Any], where: Path) -> list[Effect] | None:
    raw = user.get("expect_effects")
    if raw is None:
        if user.get("expect"):
            raise EpisodeError(f"{where}: the expectations are stored only as text ('expect'), not as "
                               "'expect_effects' (an episode of an older format)")
        return None
    kinds = get_args(EffectKind)
    if not isinstance(raw, list) or not all(isinstance(e, dict) and e.get("kind") in kinds for e in raw):
        raise EpisodeError(f"{where}: 'expect_effects' must be a list of effects, each with a 'kind' of "
                           f"{', '.join(kinds)}")
    try:
        return [Effect(**{k: tuple(v) if isinstance(v, list) else v for k, v in e.items()}) for e in raw]
    except TypeError as exc:
        raise EpisodeError(f"{where}: 'expect_effects' is not a list of effects ({exc})") from None


def replay(folder: str | Path, tol_m: float = TOL_M) -> ReplayResult:
    """Run the episode in ``folder`` again (see the module docstring); :class:`EpisodeError` for a bad folder."""
    from famhri_rt.sim.world import build_world  # first: famhri_rt.sim picks MUJOCO_GL=egl before mujoco loads
    from famhri_rt import sim_state
    from famhri_rt.agents.errors import AgentConfigError
    from famhri_rt.gaze.errors import GazeError
    from famhri_rt.interaction import ExecutorCell, Interaction, load_recording
    from famhri_rt.sim.backend import MujocoPanda
    from famhri_rt.sim.executor_channels import SimChannels
    from famhri_rt.sim.judge import Judge
    from famhri_rt.sim.scenarios import SCENARIOS
    from famhri_rt.sim.user.detector import SimDetector
    from famhri_rt.sim.user.frames import SimFrameSource
    from famhri_rt.sim.user.user import glasses_camera
    from famhri_rt.trial import Agents, TrialSpec, _judge

    ep = load_episode(folder)
    user_json = ep.folder / "extra/user.json"
    if ep.scenario not in SCENARIOS:
        raise EpisodeError(f"{user_json}: unknown scenario {ep.scenario!r}; one of {', '.join(SCENARIOS)}")
    expect = _effects(ep.user, user_json)
    try:
        rec = load_recording(ep.inputs)
        answers = EpisodeAnswers(ep.agents)
    except (GazeError, AgentConfigError, FileNotFoundError) as exc:
        raise EpisodeError(str(exc)) from None
    try:
        world = build_world(ep.scenario, ep.seed)
        sim_state.restore(world.model, world.data, ep.sim_state, str(ep.folder / "extra/sim_state.json"))
        camera = glasses_camera(ep.T_device_rgb)
        frames = SimFrameSource(world, rec.trajectory, camera)
    except ValueError as exc:
        raise EpisodeError(str(exc)) from None
    notes = [n for n in (sim_state.version_note(ep.sim_state),) if n]
    channels = SimChannels(world)
    judge = Judge(world)
    detector = SimDetector(world)
    confirmer = RecordedConfirmer(ep.confirmations)
    cell = ExecutorCell(MujocoPanda(world), channels, frame=frames.robot_frame)
    agents = Agents(answers)
    looks = [tuple(lk) if isinstance(lk, list) else lk for lk in ep.user["looks"]]
    spec = TrialSpec(ep.scenario, ep.seed, str(ep.user["say"]), looks, expect, int(ep.user.get("user_seed", 0)),
                     execute=bool(ep.user.get("execute", True)))
    interaction = Interaction(agents.command, agents.planning, cell, detector, confirmer, execute=spec.execute)
    outcome = interaction.run(rec, frames)
    result = _judge(spec, outcome, judge, world)
    result.repeated = bool(ep.outcome.get("repeated", False))  # the stored attempt is the one replayed
    comparison = compare(ep.outcome, result.to_json(), tol_m)
    by_order = sum(m.how == "by_order" for m in answers.matches)
    if by_order:
        notes.append(f"{by_order} agent request(s) matched by agent and attempt order, not exactly "
                     f"(largest difference {max(m.max_diff for m in answers.matches):.3g})")
    if confirmer.extra:
        notes.append(f"{confirmer.extra} question(s) more than recorded (answered with no answer)")
    return ReplayResult(ep, comparison, result, answers, confirmer, world, frames, detector, cell, rec, notes)
