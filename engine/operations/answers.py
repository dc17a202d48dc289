"""The operator's answers to fcp execute's prompts: typed on the terminal, or read from a YAML
list (rehearsals, CI) and checked against the step and the prompt they answer."""
from __future__ import annotations

from pathlib import Path
from typing import Any

from fcp.errors import InvalidInput, Problem
from fcp.language.yaml_source import load_yaml
from fcp.operations.console import Console


def _parse_typed(text: str, choices: tuple[str, ...]) -> dict | None:
    """'go', 'no-go reason', 'skip: reason', 'comment text', 'hold', 'abort' -> an answer."""
    word, _, rest = text.strip().partition(" ")
    word = word.rstrip(":").lower()
    aliases = {"g": "go", "nogo": "no-go", "no_go": "no-go", "n": "no-go", "s": "skip", "h": "hold", "a": "abort",
               "c": "comment", "r": "retry"}
    word = aliases.get(word, word)
    if word not in choices:
        return None
    answer: dict[str, Any] = {"answer": word}
    rest = rest.strip().lstrip(":").strip()
    if word in ("no-go", "skip", "continue"):
        answer["reason"] = rest
    elif word == "comment":
        answer["text"] = rest
    return answer


class InteractiveAnswers:
    """Answers typed on the terminal."""

    def __init__(self, console: Console):
        self.console = console

    def get(self, step_id: str, prompt: str, choices: tuple[str, ...], need_by: bool, confirm_id: str | None) -> dict:
        c = self.console
        while True:
            answer = _parse_typed(c.ask("/".join(choices)), choices)
            if answer is None:
                c.line(f"  answer one of {', '.join(choices)} (no-go, skip and comment take a text after the word)", "yellow")
                continue
            break
        for key, label in (("reason", "reason"), ("text", "comment")):
            while key in answer and not answer[key]:
                answer[key] = c.ask(label).strip()
        if need_by and answer["answer"] in ("go", "no-go"):
            while not answer.get("by"):
                answer["by"] = c.ask("flight director's name").strip()
        if confirm_id and answer["answer"] == "go":
            answer["confirm"] = c.ask(f"CRITICAL: type the identifier {confirm_id} to release it").strip()
        return answer


class FileAnswers:
    """Answers from a YAML list (rehearsals, CI): ``- {step: ID, answer: go|no-go|skip|hold|abort|comment,
    reason:, text:, by: (Go/No-Go points), confirm: (critical TCs: the identifier typed)}``."""

    def __init__(self, path: Path, console: Console):
        data, self.smap = load_yaml(path)
        if not isinstance(data, list) or not all(isinstance(a, dict) and "step" in a and "answer" in a for a in data):
            raise InvalidInput(Problem(str(path), 1, 1, "an answers file is a YAML list of {step: ID, answer: go|no-go|"
                                                        "skip|hold|abort|comment, reason/text/by/confirm: ...}"))
        self.path, self.items, self.index, self.console = path, data, 0, console

    def get(self, step_id: str, prompt: str, choices: tuple[str, ...], need_by: bool, confirm_id: str | None) -> dict:
        if self.index >= len(self.items):
            raise InvalidInput(Problem(str(self.path), None, None,
                f"no answer left for step {step_id} ({prompt}): add one, or execute interactively"))
        item = self.items[self.index]
        line, col = self.smap.locate((self.index,))
        self.index += 1
        if str(item["step"]) != step_id:
            raise InvalidInput(Problem(str(self.path), line, col,
                f"this answer is for step {item['step']} but the execution is at step {step_id} ({prompt})"))
        if item["answer"] not in choices:
            raise InvalidInput(Problem(str(self.path), line, col,
                f"answer '{item['answer']}' at step {step_id} ({prompt}): expected one of {', '.join(choices)}"))
        answer = {k: item[k] for k in ("answer", "reason", "text", "by", "confirm") if k in item}
        for key, words in (("reason", ("no-go", "skip", "continue")), ("text", ("comment",))):
            if answer["answer"] in words and not str(answer.get(key) or "").strip():
                raise InvalidInput(Problem(str(self.path), line, col, f"answer {answer['answer']} at step {step_id} needs a {key}"))
        if need_by and answer["answer"] in ("go", "no-go") and not answer.get("by"):
            raise InvalidInput(Problem(str(self.path), line, col,
                f"step {step_id} is a Go/No-Go point: give by: (the flight director's name)"))
        self.console.echo_answer("/".join(choices), " ".join(str(answer[k]) for k in answer))
        return answer
