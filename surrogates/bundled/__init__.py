"""Surrogates shipped with the package, by name (``ttb map case-a ...``).

Each is a folder here: ``model.pt`` and ``metadata.json`` (see
:class:`surrogates.surrogate.Surrogate`), ``campaign.json`` (the campaigns it was
trained and checked on: commands, designs, seeds, run counts, held-out accuracy) and
``runs.csv`` (every training and held-out run's inputs and indices).
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path


def bundled() -> dict[str, Path]:
    """Names and folders of the bundled surrogates."""
    root = resources.files(__name__)
    return {p.name: Path(str(p)) for p in root.iterdir()
            if p.is_dir() and (Path(str(p)) / "metadata.json").is_file()}


def resolve(model: str) -> Path:
    """A bundled surrogate's folder by name, or ``model`` as a path."""
    b = bundled()
    if model in b:
        return b[model]
    p = Path(model)
    if not (p / "metadata.json").is_file():
        names = ", ".join(sorted(b)) or "none"
        raise FileNotFoundError(f"surrogate {model!r}: not a bundled name ({names}) and no "
                                "model folder (metadata.json) there")
    return p
