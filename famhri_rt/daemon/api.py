"""The daemon's HTTP API (FastAPI): JSON bodies, typed models, a server-sent event stream.

Every route is documented in ``docs/daemon.md``; the OpenAPI schema is at
``/openapi.json``. Rules that hold for every route:

- with a token, every route but ``GET /status`` needs ``Authorization: Bearer
  TOKEN`` (compared in constant time), else 401;
- a body over :data:`MAX_BODY` bytes is 413 (checked on ``Content-Length``
  and on the bytes actually received);
- a body that is not JSON or does not fit the route's model is 422 naming
  the field; for ``POST /plans`` any JSON goes to the linter, and what it
  cannot read is a 200 with ``verified: false`` and the diagnostics;
- unknown routes are 404; a busy or e-stopped arm is 409.

Handlers that do real work (linting with the kinematic pass, a scene
rebuild) are plain functions, run by the server's thread pool, so the event
loop keeps answering ``GET /status``.
"""

from __future__ import annotations

import asyncio
import hmac
import json
from pathlib import Path
from typing import Any, Literal

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse, StreamingResponse
from pydantic import BaseModel, ConfigDict, Field, model_validator
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from .orchestrator import Conflict, NotFound, Orchestrator

#: Largest request body (bytes): 1 MiB.
MAX_BODY = 1 << 20
#: Bytes of an over-long body read and dropped before the 413 (beyond, the connection just closes).
DRAIN_LIMIT = 64 << 20
#: Seconds between keep-alive comments on an idle event stream.
KEEPALIVE_S = 10.0


class InteractionBody(BaseModel):
    """``POST /interactions``: a synthetic user's command and looks, or an episode folder to run again."""

    model_config = ConfigDict(extra="forbid")
    say: str | None = Field(None, min_length=1, max_length=500, description="the spoken command")
    look: list[str] | None = Field(None, max_length=10, description="object ids or table:X,Y, one per target")
    recording: str | None = Field(None, description="an episode folder on the daemon's disk")
    answers: Literal["user", "api"] = Field("user", description="who answers the confirmations")
    user_seed: int = Field(0, ge=0, le=2**31 - 1)

    @model_validator(mode="after")
    def _one_source(self) -> InteractionBody:
        if self.recording is None and (self.say is None or self.look is None):
            raise ValueError("give say and look, or recording")
        if self.recording is not None and (self.say is not None or self.look is not None):
            raise ValueError("give say and look, or recording, not both")
        return self


class ConfirmBody(BaseModel):
    """``POST /interactions/{id}/confirm``."""

    model_config = ConfigDict(extra="forbid")
    answer: Literal["yes", "no"]


class SceneBody(BaseModel):
    """``POST /scene/reset``: the scenario and seed (the current ones when left out)."""

    model_config = ConfigDict(extra="forbid")
    scenario: Literal["S1", "S2", "S3", "S4"] | None = None
    seed: int | None = Field(None, ge=0, le=2**31 - 1)


class Guard:
    """ASGI middleware: bearer token and body size, before anything is parsed."""

    def __init__(self, app: ASGIApp, token: str | None) -> None:
        self.app, self.token = app, token

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope.get("headers", [])}
        if self.token is not None and not (scope["method"] == "GET" and scope["path"] == "/status"):
            given = headers.get("authorization", "")
            expected = f"Bearer {self.token}"
            if not hmac.compare_digest(given.encode(), expected.encode()):
                await _send_json(send, 401, {"detail": "missing or wrong bearer token"})
                return
        length = headers.get("content-length")
        if length is not None and length.isdigit() and int(length) > MAX_BODY:
            await _drain(receive, DRAIN_LIMIT)  # so the client finishes sending and reads the answer
            await _send_json(send, 413, {"detail": f"the body is over {MAX_BODY} bytes"})
            return
        seen = 0
        too_big = False

        async def counted() -> Message:
            nonlocal seen, too_big
            msg = await receive()
            if msg["type"] == "http.request":
                seen += len(msg.get("body", b""))
                if seen > MAX_BODY:
                    too_big = True
                    return {"type": "http.disconnect"}
            return msg

        started = False

        async def guarded_send(msg: Message) -> None:
            nonlocal started
            if too_big:
                if not started:
                    started = True
                    await _send_json(send, 413, {"detail": f"the body is over {MAX_BODY} bytes"})
                return
            started = started or msg["type"] == "http.response.start"
            await send(msg)

        await self.app(scope, counted, guarded_send)


async def _drain(receive: Receive, limit: int) -> None:
    """Read and drop a request body, up to ``limit`` bytes."""
    seen = 0
    while seen <= limit:
        msg = await receive()
        if msg["type"] != "http.request":
            return
        seen += len(msg.get("body", b""))
        if not msg.get("more_body", False):
            return


async def _send_json(send: Send, status: int, body: dict[str, Any]) -> None:
    data = json.dumps(body).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(data)).encode())]})
    await send({"type": "http.response.body", "body": data})


def _sse(event: dict[str, Any]) -> str:
    return f"event: {event['type']}\ndata: {json.dumps(event, default=str)}\n\n"


def create_app(orch: Orchestrator, token: str | None = None) -> FastAPI:
    """The API over ``orch``."""
    from famhri_rt.interaction.episode import is_complete, list_episodes

    app = FastAPI(title="famhri daemon", version="1", description="The FAM-HRI robot daemon (docs/daemon.md).")

    @app.exception_handler(Conflict)
    async def _conflict(request: Request, exc: Conflict) -> JSONResponse:
        return JSONResponse({"detail": str(exc)}, status_code=409)

    @app.exception_handler(NotFound)
    async def _missing(request: Request, exc: NotFound) -> JSONResponse:
        return JSONResponse({"detail": str(exc)}, status_code=404)

    @app.exception_handler(ValueError)
    async def _invalid(request: Request, exc: ValueError) -> JSONResponse:
        text = str(exc)
        field, _, msg = text.partition(": ")
        loc = ["body", *field.split(".")] if msg and " " not in field else ["body"]
        return JSONResponse({"detail": [{"loc": loc, "msg": msg or text, "type": "value_error"}]}, status_code=422)

    @app.get("/status")
    async def status() -> dict[str, Any]:
        """State, current interaction or run, tick statistics, last fault, e-stop latencies."""
        return orch.status()

    @app.get("/scene")
    async def scene() -> Any:
        """The newest perceived scene (ground truth in the simulation), as the linter reads it."""
        for _ in range(100):  # the perception feed publishes within 50 ms (after a start or a scene rebuild)
            s = orch.arm.latest_scene
            if s is not None:
                return s.model_dump(mode="json")
            await asyncio.sleep(0.02)
        return JSONResponse({"detail": "no scene yet: the perception feed has not delivered one"}, status_code=503)

    @app.get("/events")
    async def events(request: Request) -> StreamingResponse:
        """Server-sent events: state, stage, question, answer, fault, run, interaction, estop, ticks (1/s)."""
        q = orch.bus.subscribe()

        async def stream() -> Any:
            try:
                yield _sse({"type": "state", "data": {"state": orch.state}})
                while not await request.is_disconnected():
                    try:
                        event = await asyncio.wait_for(q.get(), KEEPALIVE_S)
                    except asyncio.TimeoutError:
                        yield ": keep-alive\n\n"
                        continue
                    yield _sse(event)
            finally:
                orch.bus.unsubscribe(q)

        return StreamingResponse(stream(), media_type="text/event-stream", headers={"Cache-Control": "no-cache"})

    @app.post("/interactions", status_code=202)
    def start_interaction(body: InteractionBody) -> dict[str, Any]:
        """Start one interaction (202 with its id; 409 while busy or e-stopped)."""
        job = orch.start_interaction(body.model_dump())
        return {"id": job.id}

    @app.get("/interactions/{job_id}")
    async def interaction(job_id: str) -> dict[str, Any]:
        """The interaction: the ``famhri interact --json`` object once done, plus id, state, done, question."""
        return orch.job(job_id, "interaction").to_json()

    @app.post("/interactions/{job_id}/confirm")
    async def confirm(job_id: str, body: ConfirmBody) -> dict[str, Any]:
        """The answer to the pending question (409 when none is pending)."""
        orch.confirm(job_id, body.answer == "yes")
        return {"ok": True}

    @app.post("/interactions/{job_id}/cancel")
    async def cancel(job_id: str) -> dict[str, Any]:
        """Stop the interaction; the arm brakes to rest if it was moving."""
        return orch.cancel(job_id)

    @app.post("/plans")
    async def submit_plan(request: Request) -> Any:
        """Verify a plan against the scene now and run it if it verifies (any JSON goes to the linter)."""
        raw = await request.body()
        try:
            text = raw.decode("utf-8")
            json.loads(text)
        except (UnicodeDecodeError, ValueError) as exc:
            return JSONResponse({"detail": [{"loc": ["body"], "msg": f"the body is not JSON: {exc}",
                                             "type": "json_invalid"}]}, status_code=422)
        return await asyncio.get_running_loop().run_in_executor(None, orch.submit_plan, text)

    @app.get("/runs/{job_id}")
    async def run(job_id: str) -> dict[str, Any]:
        """A plan run's progress and report (faults, metrics)."""
        return orch.job(job_id, "run").to_json(step=orch.arm.step)

    @app.post("/estop")
    def estop() -> dict[str, Any]:
        """The safe stop starts within 2 ticks; plans and interactions are refused until ``POST /reset``."""
        return orch.estop()

    @app.post("/reset")
    def reset() -> dict[str, Any]:
        """Clear the e-stop once the arm is at rest."""
        return orch.reset()

    @app.post("/scene/reset")
    def scene_reset(body: SceneBody | None = None) -> dict[str, Any]:
        """Rebuild the simulation: the given (or current) scenario and seed."""
        b = body or SceneBody()
        return orch.reset_scene(b.scenario, b.seed)

    @app.get("/episodes")
    async def episodes() -> dict[str, Any]:
        """The complete episodes stored."""
        return {"episodes": [{k: v for k, v in e.items() if k != "files"} for e in list_episodes(orch.episodes)]}

    @app.get("/episodes/{name}")
    async def episode(name: str) -> dict[str, Any]:
        """One stored episode's manifest and outcome."""
        folder = orch.episodes / name
        if "/" in name or name.startswith(".") or not is_complete(folder):
            raise NotFound(f"no episode {name!r}")
        out: dict[str, Any] = json.loads((folder / "manifest.json").read_text(encoding="utf-8"))
        outcome = folder / "outcome.json"
        if outcome.is_file():
            out["outcome"] = json.loads(outcome.read_text(encoding="utf-8"))
        out["id"], out["path"] = name, str(Path(folder).resolve())
        return out

    return Guard(app, token)  # type: ignore[return-value]
