"""Memoise a function of an immutable object (a Design) by the object's identity.

A Design is a frozen dataclass but not hashable (its ``settings`` are a dict), and hashing its
nested fields on every call would cost more than what is cached. :func:`by_identity` keys on
``id(obj)`` and holds a weak reference, so an entry dies with its object and a new object that
reuses the id never sees a stale value.
"""

from __future__ import annotations

import functools
import weakref


def by_identity(fn):
    """Cache ``fn(obj, *args, **kwargs)`` per object identity and (hashable) arguments.

    One entry per live object (its weak reference and its values by arguments): the entry goes
    when the object does, in constant time whatever the number of live objects (a fit's model
    builds and drops a design per parameter step; a sweep may hold thousands)."""
    table: dict = {}

    def forget(ref, oid):
        entry = table.get(oid)
        if entry is not None and entry[0] is ref:
            del table[oid]

    @functools.wraps(fn)
    def cached(obj, *args, **kwargs):
        key = (*args, *sorted(kwargs.items())) if kwargs else args
        entry = table.get(id(obj))
        if entry is None or entry[0]() is not obj:
            entry = table[id(obj)] = (weakref.ref(obj, functools.partial(forget, oid=id(obj))), {})
        values = entry[1]
        if key in values:
            return values[key]
        value = values[key] = fn(obj, *args, **kwargs)
        return value

    return cached
