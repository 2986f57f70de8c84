"""Free text kept out of the rules' parameters: its sha256 in its place, the text read from the stamp.

Snakemake's report copies the parameters of the job behind each of its items
into a ``<script>`` block as they are, so a run's ``description`` holding
``</script>`` would end the block there and turn what follows into markup
(an ``<img onerror=...>`` runs). The rules that need a run's free text
(:data:`FREE_TEXT`) get, as their parameter, the run's configuration with
each such value replaced by ``{"sha256": <hex digest of its UTF-8>}``
(:func:`digest_free_text`): a changed text still changes the parameter, and
reruns the rule. The job reads the text back from its configuration stamp,
which records the configuration in full (``results/<run>/stamps/``), and
checks it against the digest (:func:`restore_free_text`).

Every other string of a run's configuration is a name the schema or the
package restricts (run names, labels, integrators, enumerations, the names
of T' grids, the columns and variables of data files).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

#: Top-level keys of a run's configuration that hold free text.
FREE_TEXT = ("description",)


def _sha256(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


def digest_free_text(config: dict) -> dict:
    """``config`` (a copy, in its order) with each :data:`FREE_TEXT` string replaced by ``{"sha256": hex}``."""
    return {
        key: {"sha256": _sha256(value)} if key in FREE_TEXT and isinstance(value, str) else value
        for key, value in config.items()
    }


def restore_free_text(config: dict, stamp) -> dict:
    """``config`` from :func:`digest_free_text` with its texts again, read from the configuration stamp ``stamp``.

    Raises
    ------
    ValueError
        If the stamp's text is not the one digested (the configuration
        changed after the job was planned), naming the stamp and the key.
    """
    recorded = json.loads(Path(stamp).read_text())
    restored = dict(config)
    for key in FREE_TEXT:
        digest = config.get(key)
        if not isinstance(digest, dict):
            continue
        text = recorded.get(key)
        if not isinstance(text, str) or _sha256(text) != digest.get("sha256"):
            raise ValueError(
                f"{stamp}: its {key} is not the one this job was planned with (sha256 {digest.get('sha256')}): "
                "the configuration changed since; run snakemake again"
            )
        restored[key] = text
    return restored
