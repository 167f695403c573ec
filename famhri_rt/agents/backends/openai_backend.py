"""The ``openai`` backend: any OpenAI-compatible chat-completions server (GPT-4o, vLLM, llama.cpp, Ollama).

:class:`OpenAISettings` holds where and how to call (:meth:`OpenAISettings.from_env`
reads ``FAMHRI_LLM_*``, falling back to ``OPENAI_BASE_URL`` / ``OPENAI_API_KEY``);
the API key is a :class:`~pydantic.SecretStr`, never printed, logged, recorded or
put in an error message. :class:`OpenAIBackend` sends the messages of
:mod:`famhri_rt.agents.prompt_messages` through the official ``openai`` client,
created once per backend.

Retries are the SDK's own: a connection error, a timeout, HTTP 408, 409, 429 and
5xx are sent again up to ``max_retries`` times with exponential backoff (or the
server's ``retry-after``), inside one call. They are counted per call in
:attr:`CallRecord.retries` (``retries_taken`` of the raw response; for a call
that fails in the end, the SDK's ``on_call_finished`` event). A bad answer is not
a retry: the agent regenerates, which is another call.

Structured output: the plan is asked for with the strict JSON Schema of the DSL
(:func:`famhri_rt.dsl.schema.plan_schema`, without ``$schema``), the command
analysis with a strict schema of :class:`CommandAnswer` whose ``category`` is an
enum of the request's categories, ``stuff`` and ``table``. A server that rejects
``response_format`` (HTTP 400/422 naming it, ``json_schema`` or "not supported")
is asked again without it, and structured output stays off for this backend; the
agents read JSON from prose anyway.

:meth:`OpenAIBackend.answer` never raises: every failure (timeout, HTTP error
after the retries, connection error, empty answer) is an
:class:`~famhri_rt.agents.backend.Answer` with ``text=None`` and the error. With
``record_to`` set, every call is appended to that JSONL file in the replay format
(:func:`.replay.write_recording`).
"""

from __future__ import annotations

import copy
import json
import logging
import os
import threading
import time
from pathlib import Path
from typing import Any

import openai
from openai.lib._pydantic import to_strict_json_schema
from pydantic import BaseModel, ConfigDict, Field, SecretStr, ValidationError

from famhri_rt.dsl.schema import plan_schema

from ..backend import AgentRequest, Answer
from ..contracts import STUFF, TABLE, CallRecord, CommandRequest, Kind
from ..errors import AgentConfigError
from ..prompt_messages import messages_for
from .replay import write_recording

log = logging.getLogger(__name__)

DEFAULT_MODEL = "gpt-4o"
#: What a local server that checks no key gets (the SDK needs a non-empty string).
NO_KEY = "not-needed"

#: Settings field -> environment variables, first found wins.
ENV_VARS: dict[str, tuple[str, ...]] = {
    "base_url": ("FAMHRI_LLM_BASE_URL", "OPENAI_BASE_URL"),
    "model": ("FAMHRI_LLM_MODEL",),
    "api_key": ("FAMHRI_LLM_API_KEY", "OPENAI_API_KEY"),
    "timeout_s": ("FAMHRI_LLM_TIMEOUT_S",),
    "max_retries": ("FAMHRI_LLM_MAX_RETRIES",),
    "temperature": ("FAMHRI_LLM_TEMPERATURE",),
}

_REJECTS_FORMAT = ("response_format", "json_schema", "not supported", "unsupported")


class OpenAISettings(BaseModel):
    """Where and how the backend calls: server, model, key, timeout (s) per request, SDK retries."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    base_url: str | None = Field(default=None, description="e.g. http://localhost:8000/v1; None = api.openai.com")
    model: str = DEFAULT_MODEL
    api_key: SecretStr = SecretStr(NO_KEY)
    timeout_s: float = Field(default=20.0, gt=0.0, description="per HTTP request, each retry included")
    max_retries: int = Field(default=2, ge=0, description="SDK retries of one call")
    temperature: float | None = Field(default=0.0, ge=0.0, le=2.0, description="None: not sent")
    structured: bool = Field(default=True, description="send a strict json_schema response_format")
    record_to: Path | None = Field(default=None, description="append every call to this JSONL file (replay format)")

    @classmethod
    def from_env(cls, **overrides: Any) -> OpenAISettings:
        """Settings from the environment (:data:`ENV_VARS`), then ``overrides``; ``None`` overrides are ignored."""
        unknown = sorted(set(overrides) - set(cls.model_fields))
        if unknown:
            raise AgentConfigError(f"unknown openai backend option(s) {', '.join(unknown)}; "
                                   f"known: {', '.join(cls.model_fields)}")
        values: dict[str, Any] = {}
        source: dict[str, str] = {}
        for field, names in ENV_VARS.items():
            for name in names:
                if os.environ.get(name, "").strip():
                    values[field], source[field] = os.environ[name].strip(), f"${name}"
                    break
        for field, value in overrides.items():
            if value is not None:
                values[field], source[field] = value, f"option {field}"
        try:
            return cls.model_validate(values)
        except ValidationError as exc:  # messages without the input values: one may be the key
            what = "; ".join(f"{source.get(str(e['loc'][0]), e['loc'][0])}: {e['msg']}" for e in exc.errors())
            raise AgentConfigError(f"invalid openai backend settings: {what}") from None


class CommandTarget(BaseModel):
    """One physical target of the command, at the word said while looking at it."""

    model_config = ConfigDict(extra="forbid")
    word: str = Field(description="one word of the command, said while looking at the target")
    index: int = Field(description="0-based position of word in the command")
    noun: str | None = Field(description="the noun as spoken, null for a bare pronoun")
    category: str = Field(description="a scene category, 'stuff' (any object) or 'table' (a place)")
    kind: Kind
    same_as: int | None = Field(description="index in targets of the earlier entry this repeats, else null")


class CommandAnswer(BaseModel):
    """The targets of the command, in order of first mention."""

    model_config = ConfigDict(extra="forbid")
    targets: list[CommandTarget]


#: The wire model's strict schema, by the SDK's own converter (every property required, no extras,
#: null as anyOf); ``start``/``end`` are not in it: the agent takes them from the words.
_COMMAND_SCHEMA = to_strict_json_schema(CommandAnswer)


def response_format_for(request: AgentRequest) -> dict[str, Any]:
    """The strict ``json_schema`` response format of the request's agent."""
    if request.agent == "plan":
        schema = {k: v for k, v in plan_schema().items() if k != "$schema"}
        return {"type": "json_schema", "json_schema": {"name": "plan", "strict": True, "schema": schema}}
    schema = copy.deepcopy(_COMMAND_SCHEMA)
    categories = request.input.scene_categories() if isinstance(request.input, CommandRequest) else ()
    enum = list(dict.fromkeys([*categories, STUFF, TABLE]))
    schema["$defs"]["CommandTarget"]["properties"]["category"]["enum"] = enum
    return {"type": "json_schema", "json_schema": {"name": "command_analysis", "strict": True, "schema": schema}}


def rejects_response_format(exc: openai.APIStatusError) -> bool:
    """True for an HTTP 400/422 that says the server does not take ``response_format``."""
    if exc.status_code not in (400, 422):
        return False
    text = f"{exc.message} {json.dumps(exc.body, default=str)}".lower()
    return any(w in text for w in _REJECTS_FORMAT)


def _content(completion: Any) -> tuple[str | None, str | None]:
    choices = getattr(completion, "choices", None) or []
    if not choices:
        return None, "the server answered with no choices"
    message = choices[0].message
    if getattr(message, "refusal", None):
        return None, f"the model refused: {message.refusal}"
    if not message.content or not message.content.strip():
        return None, f"empty answer (finish_reason {choices[0].finish_reason})"
    return message.content, None


class OpenAIBackend:
    """Chat completions through the ``openai`` client (see the module docstring); never raises in :meth:`answer`."""

    name = "openai"

    def __init__(self, settings: OpenAISettings | None = None) -> None:
        self.settings = settings if settings is not None else OpenAISettings.from_env()
        self.structured = self.settings.structured  # turned off for good when the server rejects response_format
        self._local = threading.local()  # retries of the current call, from the SDK's on_call_finished
        s = self.settings
        options = {"base_url": s.base_url, "api_key": s.api_key.get_secret_value(), "timeout": s.timeout_s,
                   "max_retries": s.max_retries}
        try:
            try:
                self._client = openai.OpenAI(**options, on_call_finished=self._finished)
            except TypeError:  # an SDK without call observers: the retries of a failed call are not counted
                self._client = openai.OpenAI(**options)
        except openai.OpenAIError as exc:
            raise AgentConfigError(f"cannot create the openai client: {self._scrub(str(exc))}") from None

    def __repr__(self) -> str:
        return f"OpenAIBackend({self.settings!r})"

    def close(self) -> None:
        """Close the HTTP connections of the client."""
        self._client.close()

    def _finished(self, event: Any) -> None:
        self._local.retries = int(getattr(event, "retries_sent", 0))

    def _seen_retries(self) -> int:
        return int(getattr(self._local, "retries", 0))

    def _scrub(self, text: str) -> str:
        key = self.settings.api_key.get_secret_value()
        if key and key != NO_KEY:
            text = text.replace(key, "***")
        return text if len(text) <= 400 else text[:400] + "..."

    def _send(self, messages: list[dict[str, str]], fmt: dict[str, Any] | None) -> tuple[Any, int]:
        """One SDK call, its retries included: the completion and the retries taken."""
        self._local.retries = 0
        kwargs: dict[str, Any] = {"model": self.settings.model, "messages": messages}
        if self.settings.temperature is not None:
            kwargs["temperature"] = self.settings.temperature
        if fmt is not None:
            kwargs["response_format"] = fmt
        raw = self._client.chat.completions.with_raw_response.create(**kwargs)
        return raw.parse(), int(raw.retries_taken)

    def _error(self, exc: Exception) -> str:
        where = self.settings.base_url or "api.openai.com"
        if isinstance(exc, openai.APITimeoutError):
            return f"timeout after {self.settings.timeout_s} s"
        if isinstance(exc, openai.APIConnectionError):
            return f"cannot connect to {where}: {exc.__cause__ or exc}"
        if isinstance(exc, openai.APIStatusError):
            body = exc.body if isinstance(exc.body, dict) else {}
            return f"HTTP {exc.status_code} from {where}: {body.get('message') or exc.message}"
        return f"{type(exc).__name__}: {exc}"

    def answer(self, request: AgentRequest) -> Answer:
        """The server's answer to ``request``, or ``text=None`` with why; one call, SDK retries included."""
        t0 = time.perf_counter()
        text: str | None = None
        error: str | None = None
        completion: Any = None
        retries = before = 0  # SDK retries of this call; before = those of a request rejected for its format
        self._local.retries = 0
        extra: dict[str, Any] = {}
        try:
            messages = messages_for(request)
            fmt = response_format_for(request) if self.structured else None
            try:
                completion, retries = self._send(messages, fmt)
            except openai.APIStatusError as exc:
                if fmt is None or not rejects_response_format(exc):
                    raise
                before, self.structured, fmt = self._seen_retries(), False, None
                extra["fallback"] = f"the server rejected response_format (HTTP {exc.status_code}); asked without it"
                log.warning("%s: %s; structured output is off for this backend", self.settings.base_url, extra["fallback"])
                completion, retries = self._send(messages, None)
                retries += before
            extra["structured"] = fmt is not None
            text, error = _content(completion)
        except Exception as exc:  # never raise: every failure is an answer without text
            retries = before + self._seen_retries()
            error = self._error(exc) + (f" (after {retries} {'retry' if retries == 1 else 'retries'})" if retries else "")
        usage = getattr(completion, "usage", None)
        record = CallRecord(backend=self.name, agent=request.agent, latency_ms=(time.perf_counter() - t0) * 1e3,
                            prompt_tokens=getattr(usage, "prompt_tokens", None),
                            completion_tokens=getattr(usage, "completion_tokens", None),
                            retries=retries, error=None if error is None else self._scrub(error))
        answer = Answer(text=text, record=record, extra=extra)
        if self.settings.record_to is not None:
            try:
                write_recording(self.settings.record_to, request, answer)
            except OSError as exc:
                log.warning("cannot record the call to %s: %s", self.settings.record_to, exc)
        return answer
