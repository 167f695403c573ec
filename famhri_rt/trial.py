"""One interaction of a synthetic user with the simulated Panda, judged by what the user meant.

A composition root, like :mod:`famhri_rt.campaign`: it puts the simulation
(world, synthetic user, its frames, detector and answers) and the interaction
pipeline together, for ``famhri interact``, ``famhri eval`` and the tests.

1. The scenario's world; the looks (object ids or table points) are checked
   against its scene.
2. The command agent reads the typed command once to learn which word names
   each target: the user looks at look k while saying that word. The looks
   must be one per target without ``same_as``.
3. The synthetic user speaks, moves its head and looks; its Aria recording is
   written and read back with the real readers (one code path with a real
   recording).
4. :class:`~famhri_rt.interaction.Interaction` runs; when the user refused
   every candidate of a target (C4) the user repeats the command once.
5. Success: every expected effect holds on the simulation's ground truth
   (``expect``), or, without it, the referred objects equal the looks and the
   plan's intended effects hold. Picking the wrong twin is a failure.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from famhri_rt.agents import CommandAgent, PlanningAgent, make_backend, request_of
from famhri_rt.agents.backend import Backend
from famhri_rt.agents.backends.recording import RecordingBackend
from famhri_rt.agents.text_words import words_from_text
from famhri_rt.dsl.bind import bind_pixels
from famhri_rt.effects import Effect, intended_effects
from famhri_rt.interaction import ExecutorCell, Interaction, InteractionOutcome, load_recording
from famhri_rt.interaction.episode import EpisodeWriter, overlay

Look = str | tuple[float, float]

#: Seed offset of the repeated command (C4): another utterance, other gaze.
REPEAT_SEED = 1000


@dataclass
class TrialSpec:
    """What the user says and means, in which scenario, and how it behaves."""

    scenario: str
    seed: int
    say: str
    looks: list[Look]
    expect: list[Effect] | None = None
    user_seed: int = 0
    options: Any = None  # famhri_rt.sim.user.options.UserOptions
    execute: bool = True


@dataclass
class TrialResult:
    """The outcome, its verdicts, whether the user had to repeat the command, and the episode folder."""

    spec: TrialSpec
    outcome: InteractionOutcome
    success: bool
    verdicts: list[dict[str, Any]] = field(default_factory=list)
    looks_ok: bool = False
    repeated: bool = False
    episode: Path | None = None

    def to_json(self) -> dict[str, Any]:
        """The ``famhri interact --json`` object."""
        return {"success": self.success, **self.outcome.to_json(), "effects": self.verdicts,
                "looks_ok": self.looks_ok, "repeated": self.repeated,
                "episode": str(self.episode) if self.episode else None}


def check_looks(looks: list[Look], ids: list[str]) -> None:
    """``ValueError`` for a look that is neither an object of the scene nor a table point."""
    for k, look in enumerate(looks):
        if isinstance(look, str) and look not in ids:
            raise ValueError(f"--look {k + 1}: unknown object {look!r}; the scene has {', '.join(ids)}")


def parse_look(text: str) -> Look:
    """``fruit_1`` or ``table:X,Y`` (m) as a look."""
    if not text.startswith("table:"):
        return text
    try:
        x, y = (float(v) for v in text[len("table:"):].split(","))
    except ValueError:
        raise ValueError(f"--look {text!r}: a table point is table:X,Y in metres") from None
    return (x, y)


def spans_for(agent: CommandAgent, say: str, n_looks: int) -> list[tuple[int, int]]:
    """The word of each target without ``same_as`` (the user looks while saying it), checked against the looks."""
    out = agent.analyse(request_of(words_from_text(say)))
    if out.analysis is None:
        raise ValueError(f"the command agent could not read {say!r}: {out.error}")
    distinct = out.analysis.distinct()
    if len(distinct) != n_looks:
        words = ", ".join(f"{out.analysis.targets[i].word!r}" for i in distinct)
        raise ValueError(f"the command names {len(distinct)} target(s) ({words}); give one --look for each, "
                         f"in order (got {n_looks})")
    return [(out.analysis.targets[i].index, out.analysis.targets[i].index) for i in distinct]


class Agents:
    """One pair of agents over one recorded backend, reused across trials (the model loads once)."""

    def __init__(self, backend: Backend | str = "embedded", kinematic: bool = True) -> None:
        inner = make_backend(backend) if isinstance(backend, str) else backend
        self.backend = RecordingBackend(inner)
        self.command = CommandAgent(self.backend)
        self.planning = PlanningAgent(self.backend, kinematic=kinematic)


@dataclass
class Robot:
    """Where a trial's arm is, when it is not an executor over the trial's own world (the daemon's arm).

    ``world``: the world the user, the frames and the judge see; ``cell(frames)``: the robot side of the
    pipeline; ``sync()``: bring ``world`` up to date (before the user speaks and before judging);
    ``confirmer``: answers instead of the synthetic user; ``on_stage``: told of each stage as it ends."""

    world: Any
    cell: Callable[[Any], Any]
    sync: Callable[[], Any] = lambda: None
    confirmer: Any = None
    on_stage: Callable[[Any], None] | None = None
    episode: str | None = None  # the episode's folder name (default: scenario, seed and user seed)


def run_trial(spec: TrialSpec, agents: Agents, out_dir: str | Path | None = None,
              robot: Robot | None = None) -> TrialResult:
    """Build, run and judge one trial (see the module docstring); ``robot`` puts it on an arm elsewhere."""
    from famhri_rt.sim.executor_channels import SimChannels
    from famhri_rt.sim.judge import Judge
    from famhri_rt.sim.user.options import UserOptions
    from famhri_rt.sim.world import build_world

    if robot is not None:
        robot.sync()
    world = build_world(spec.scenario, spec.seed) if robot is None else robot.world
    channels = SimChannels(world)
    check_looks(spec.looks, channels.latest().ids)
    spans = spans_for(agents.command, spec.say, len(spec.looks))
    judge = Judge(world)
    options = spec.options or UserOptions()
    with tempfile.TemporaryDirectory(prefix="famhri-user-") as tmp:
        outcome, s = _attempt(world, channels, spec, spans, options, agents, spec.user_seed, Path(tmp) / "try1",
                              robot)
        repeated = False
        if outcome.failure_stage in ("confirm", "fusion") and outcome.confirmations:  # C4: say it again, once
            repeated = True
            s.frames.close()
            if robot is not None:
                robot.sync()
            outcome, s = _attempt(world, channels, spec, spans, options, agents, spec.user_seed + REPEAT_SEED,
                                  Path(tmp) / "try2", robot)
        if robot is not None:
            robot.sync()
        result = _judge(spec, outcome, judge, world)
        result.repeated = repeated
        if out_dir is not None:
            result.episode = _write_episode(result, out_dir, s.rec, s.frames, s.detector, agents, Path(tmp),
                                            sim_state=s.sim_state, name=robot.episode if robot else None)
        s.frames.close()
    return result


@dataclass
class Staged:
    """One attempt's parts: the synthetic user, its recording read back, frames, detector, answers, arm, pipeline."""

    user: Any
    rec: Any
    frames: Any
    detector: Any
    confirmer: Any
    cell: ExecutorCell
    interaction: Interaction
    sim_state: dict[str, Any] | None = None  # the world's MuJoCo state before the user spoke (famhri_rt.sim_state)


def stage(world: Any, channels: Any, spec: TrialSpec, spans: list[tuple[int, int]], options: Any, agents: Agents,
          user_seed: int, folder: Path, cell: Callable[[Any], Any] | None = None,
          confirmer: Any = None) -> Staged:
    """The synthetic user speaks and looks (its recording written to ``folder`` and read back), and the pipeline
    is put together over the world: glasses frames, ground-truth detector, truthful answers, the executor.

    ``cell(frames)`` builds the robot side instead of an :class:`ExecutorCell` over the world (the daemon's arm
    runs in its own process); ``confirmer`` answers instead of the synthetic user (the daemon's API).
    ``Staged.sim_state`` is the world's state at the start of the attempt, before the user speaks (the episode's
    ``extra/sim_state.json``, from which ``famhri replay`` starts)."""
    from famhri_rt.sim.backend import MujocoPanda  # famhri_rt.sim first: it picks MUJOCO_GL before mujoco loads
    from famhri_rt.sim.user.confirmer import SimConfirmer
    from famhri_rt.sim.user.detector import SimDetector
    from famhri_rt.sim.user.frames import SimFrameSource
    from famhri_rt.sim.user.user import make_user, write_recording

    from famhri_rt import sim_state

    start = sim_state.capture(world.model, world.data)
    user = make_user(world, spec.say, spec.looks, spans, options, seed=user_seed)
    write_recording(user, folder)
    rec = load_recording(folder)
    frames = SimFrameSource(world, rec.trajectory, user.camera)
    detector = SimDetector(world)
    if confirmer is None:
        confirmer = SimConfirmer(spec.looks, hover=lambda: world.tcp_pose()[0])
    robot = cell(frames) if cell is not None else ExecutorCell(MujocoPanda(world), channels, frame=frames.robot_frame)
    agents.backend.clear()
    interaction = Interaction(agents.command, agents.planning, robot, detector, confirmer, execute=spec.execute)
    return Staged(user, rec, frames, detector, confirmer, robot, interaction, start)


def _attempt(world: Any, channels: Any, spec: TrialSpec, spans: list[tuple[int, int]], options: Any, agents: Agents,
             user_seed: int, folder: Path, robot: Robot | None = None) -> tuple[InteractionOutcome, Staged]:
    if robot is None:
        s = stage(world, channels, spec, spans, options, agents, user_seed, folder)
    else:
        s = stage(world, channels, spec, spans, options, agents, user_seed, folder, cell=robot.cell,
                  confirmer=robot.confirmer)
        s.interaction.on_stage = robot.on_stage
    return s.interaction.run(s.rec, s.frames), s


def _judge(spec: TrialSpec, outcome: InteractionOutcome, judge: Any, world: Any) -> TrialResult:
    looks = [lk if isinstance(lk, str) else {"table": [round(lk[0], 4), round(lk[1], 4)]} for lk in spec.looks]
    looks_ok = _same_looks(outcome.referred, looks)
    plan = outcome.plan_outcome.typed if outcome.plan_outcome else None
    completed = outcome.execution is not None and outcome.execution.completed
    if spec.expect is not None:
        effects = list(spec.expect)
    elif plan is not None and outcome.plan_scene is not None:
        effects = intended_effects(bind_pixels(plan, outcome.plan_scene), outcome.plan_scene)
    else:
        effects = []
    verdicts = judge.judge(effects, completed=completed) if (completed and effects) else []
    held = bool(verdicts) and all(v.held for v in verdicts)
    success = outcome.failure is None and completed and held and (spec.expect is not None or looks_ok)
    if outcome.failure is None and not success:
        outcome.failure_stage = "judge"
        outcome.failure = ("I acted on something else than you meant" if spec.expect is None and not looks_ok
                           else "what you asked for did not come out: " +
                           ", ".join(v.effect.describe() for v in verdicts if not v.held))
    return TrialResult(spec, outcome, success, [v.to_json() for v in verdicts], looks_ok)


def _same_looks(referred: list[Any], looks: list[Any], tol_m: float = 0.05) -> bool:
    if len(referred) != len(looks):
        return False
    for r, lk in zip(referred, looks):
        if isinstance(lk, str) != isinstance(r, str):
            return False
        if isinstance(lk, str) and r != lk:
            return False
        if isinstance(lk, dict) and sum((a - b) ** 2 for a, b in zip(r["table"], lk["table"])) ** 0.5 > tol_m:
            return False
    return True


def _write_episode(result: TrialResult, out_dir: str | Path, rec: Any, frames: Any, detector: Any, agents: Agents,
                   tmp: Path, sim_state: dict[str, Any] | None = None, name: str | None = None) -> Path:
    """The episode of ``result`` under ``out_dir`` (format: :mod:`famhri_rt.interaction.episode`); ``sim_state``
    (:attr:`Staged.sim_state` of the attempt whose inputs are stored) goes to ``extra/sim_state.json``."""
    spec, outcome = result.spec, result.outcome
    ep = EpisodeWriter(out_dir, name or f"{spec.scenario}_seed{spec.seed}_user{spec.user_seed}")
    ep.words(rec.words)
    folder = tmp / ("try2" if result.repeated else "try1")
    ep.inputs(p for p in sorted(folder.iterdir()) if p.name != "user.json")
    ep.json("extra/user.json", {"user_file": (folder / "user.json").read_text(encoding="utf-8"),
                                "scenario": spec.scenario, "seed": spec.seed, "say": spec.say,
                                "looks": [lk if isinstance(lk, str) else list(lk) for lk in spec.looks],
                                "expect": [e.describe() for e in spec.expect] if spec.expect else None,
                                "expect_effects": [asdict(e) for e in spec.expect] if spec.expect else None,
                                "user_seed": spec.user_seed + (REPEAT_SEED if result.repeated else 0),
                                "execute": spec.execute})
    if sim_state is not None:
        ep.json("extra/sim_state.json", sim_state, indent=None)
    detections: dict[str, Any] = {}
    for t in outcome.targets:
        ep.json(f"gaze/target_{t.index}.json", t.windows)
    for t in outcome.targets:  # the glasses frame of each try, with its detections and the gaze drawn on it
        for k, (frame, gaze) in enumerate(zip(t.frames, t.windows)):
            dets = detector.detect(frame, None, "human")
            ep.frame(f"frames/human_{frame.t_us}.png", frame)
            detections[f"human_{frame.t_us}"] = [{"id": d.id, "category": d.category, "box": list(d.box)} for d in dets]
            ep.image(f"overlays/target_{t.index}_try{k + 1}.png", overlay(frame, gaze, dets, t.human_label))
    if outcome.robot_frame is not None:  # the frame the objects were aligned in, before the arm moved
        ep.frame("frames/robot.png", outcome.robot_frame)
        detections["robot"] = [{"id": d.id, "category": d.category, "box": list(d.box)} for d in outcome.robot_detections]
    ep.json("detections.json", detections)
    ep.jsonl("agents.jsonl", agents.backend.lines())
    plan = outcome.plan_outcome
    ep.json("plan.json", {"plan": plan.plan if plan else None, "attempts": plan.attempts if plan else 0,
                          "diagnostics": plan.diagnostics if plan else []})
    ep.json("outcome.json", result.to_json())
    return ep.close({"success": result.success, "failure": outcome.failure, "scenario": spec.scenario,
                     "seed": spec.seed, "say": spec.say})
