"""One place for each name: the registries of coaches, trains, profile pairs,
irregularity spectra and event kinds (bridge types: :mod:`ttb_env.bridge.types`).

Each entry is defined once, in the module that implements it, which registers it here on
import. The scenario schema, the command line's help, the environments' choices and
``ttb scenarios --keys`` read the names from these registries, so adding a coach, a
train, a profile pair, a spectrum or an event kind is one entry in one module::

    from ttb_env.registry import TRAINS
    TRAINS.register("my-emu", TrainEntry(coaches=("my-car",) * 4, ...))

This module imports no physics: a registry imports the modules that fill it the first
time its names are asked for, so the schema can list the allowed values without pulling
in numba kernels or FE builders at import.
"""
from __future__ import annotations

import importlib
from collections.abc import Iterator, Mapping
from typing import Any


class Registry(Mapping):
    """Named entries of one kind, filled by the modules that implement them.

    Parameters
    ----------
    kind : str
        What an entry is, for messages ("train", "profile pair").
    key : str
        The scenario key whose values are these names (``train.consist``).
    modules : tuple of str
        Modules that register the bundled entries when imported.
    fixed : tuple of str
        Names that are valid values without an entry (``"none"`` of a spectrum).
    """

    def __init__(self, kind: str, key: str, modules: tuple[str, ...] = (),
                 fixed: tuple[str, ...] = ()):
        self.kind, self.key = kind, key
        self._modules, self._fixed = tuple(modules), tuple(fixed)
        self._entries: dict[str, Any] = {}
        self._loaded = self._loading = False

    def _load(self) -> None:
        if self._loaded or self._loading:
            return                            # done, or a module of ours is importing
        self._loading = True
        try:
            for m in self._modules:
                importlib.import_module(m)
        finally:
            self._loading = False
        self._loaded = True                   # only once every module imported

    def register(self, name: str, entry: Any = None, *, replace: bool = False) -> Any:
        """Add ``entry`` under ``name`` (refused if the name is taken, unless
        ``replace``); returns the entry."""
        if not isinstance(name, str) or not name:
            raise ValueError(f"{self.kind} name {name!r}: must be a non-empty string")
        if (name in self._entries or name in self._fixed) and not replace:
            raise ValueError(f"{self.kind} {name!r} is registered twice")
        self._entries[name] = entry
        return entry

    def unregister(self, name: str) -> None:
        """Remove ``name`` (a test's throwaway entry)."""
        self._entries.pop(name, None)

    def names(self) -> tuple[str, ...]:
        """Every valid value of :attr:`key`, the fixed ones first, in registration order."""
        self._load()
        return (*self._fixed, *self._entries)

    def __getitem__(self, name: str) -> Any:
        self._load()
        try:
            return self._entries[name]
        except KeyError:
            raise KeyError(f"{self.key} = {name!r}: no such {self.kind}; one of "
                           f"{', '.join(self._entries)}") from None

    def get_entry(self, name: str) -> Any:
        """:meth:`__getitem__` raising ``ValueError`` (a bad value, not a bug)."""
        try:
            return self[name]
        except KeyError as exc:
            raise ValueError(exc.args[0]) from None

    def __iter__(self) -> Iterator[str]:
        self._load()
        return iter(dict(self._entries))

    def __len__(self) -> int:
        self._load()
        return len(self._entries)

    def __contains__(self, name: object) -> bool:
        self._load()
        return name in self._entries

    def __repr__(self) -> str:
        return f"Registry({self.kind!r}: {', '.join(self.names()) if self._loaded else '...'})"


#: coaches (a train's cars): :class:`ttb_env.vehicle.parameters.CoachParams`
COACHES = Registry("coach", "coach", ("ttb_env.vehicle.parameters",))
#: bundled trains (``train.consist``): :class:`ttb_env.vehicle.parameters.TrainEntry`
TRAINS = Registry("train", "train.consist", ("ttb_env.vehicle.parameters",))
#: wheel-rail profile pairs (``contact.profile``): :class:`ttb_env.contact.pairs.ProfilePair`;
#: ``"train"``: the pair of the line the train runs on (its ``TrainEntry.profile``)
PROFILE_PAIRS = Registry("profile pair", "contact.profile", ("ttb_env.contact.pairs",),
                         fixed=("train",))
#: track irregularity spectra (``track.irregularity``): their PSD functions
SPECTRA = Registry("irregularity spectrum", "track.irregularity", ("ttb_env.track.spectra",),
                   fixed=("none",))
#: load events (``event.type``): :class:`ttb_env.events.kinds.EventKind`
EVENT_KINDS = Registry("event kind", "event.type", ("ttb_env.events.kinds",))
