"""Target of the daemon's request bodies (``famhri serve``): each body through the routes' own validation.

``daemon``: the bytes of one request body are read by every body model of the
API (:class:`~famhri_rt.daemon.api.InteractionBody`, ``ConfirmBody``,
``SceneBody``) exactly as FastAPI reads them (``model_validate_json``); a
``ValidationError`` is the documented 422. A body that fits
``InteractionBody`` has its looks parsed as the orchestrator does
(:func:`famhri_rt.trial.parse_look`), whose ``ValueError`` is the documented
422 naming the look. ``POST /plans`` bodies go to the linter, fuzzed as
``lint``. Anything else raised is a traceback.
"""

from __future__ import annotations

import json

from ..mixes import json_inputs
from ..target import Target, register
from ..workspace import Workspace

SEEDS: tuple[str, ...] = (
    json.dumps({"say": "put this on that plate", "look": ["fruit_1", "plate_2"]}),
    json.dumps({"say": "put this there", "look": ["cup_1", "table:0.5,-0.1"], "answers": "api", "user_seed": 3}),
    json.dumps({"recording": "/tmp/episodes/S3_seed1_user0"}),
    json.dumps({"answer": "yes"}),
    json.dumps({"answer": "no"}),
    json.dumps({"scenario": "S4", "seed": 2}),
    json.dumps({}),
)
VOCABULARY: tuple[str, ...] = ("say", "look", "answers", "api", "user", "user_seed", "recording", "answer", "yes",
                               "no", "scenario", "seed", "S1", "table:", "table:1,2", "fruit_1")


def _feed(data: bytes, ws: Workspace) -> str:
    from pydantic import ValidationError

    from famhri_rt.daemon.api import ConfirmBody, InteractionBody, SceneBody
    from famhri_rt.trial import parse_look

    answered = False
    for model in (InteractionBody, ConfirmBody, SceneBody):
        try:
            body = model.model_validate_json(data)
        except ValidationError:
            continue
        answered = True
        if isinstance(body, InteractionBody) and body.look is not None:
            try:
                [parse_look(x) for x in body.look]
            except ValueError as exc:
                if not str(exc):
                    raise AssertionError("a look's error says nothing") from exc
    return "answer" if answered else "error"


register(Target("daemon", "famhri serve request bodies through the API's body models and look parser",
                json_inputs(SEEDS, VOCABULARY), _feed, suffix=".json", setup=lambda: __import__("famhri_rt.daemon.api")))
