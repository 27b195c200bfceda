"""Every results document a test writes is checked against the JSON Schema navproof ships."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import pytest

from proofs.schema import validation_errors

_checked: set[tuple[Path, int]] = set()


@pytest.fixture(autouse=True)
def _results_documents_follow_the_schema(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """After each test, each results document (JSON with ``obligations``) under the temporary folders validates."""
    yield
    for path in tmp_path_factory.getbasetemp().rglob("*.json"):
        key = (path, path.stat().st_mtime_ns)
        if key in _checked:
            continue
        _checked.add(key)
        try:
            doc = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError, RecursionError):  # not a document navproof wrote (the tool fuzz writes garbage)
            continue
        if isinstance(doc, dict) and "obligations" in doc:
            errors = validation_errors(doc)
            assert not errors, f"{path} breaks proofs/results.schema.json: {errors[:3]}"
