"""OpenFOAM dictionaries from nested Python values: one writer for every case file."""

from __future__ import annotations

from collections.abc import Mapping


def foam_file(cls: str, obj: str, entries: Mapping, location: str | None = None) -> str:
    """The text of an OpenFOAM dictionary file: a ``FoamFile`` header and ``entries``.

    Parameters
    ----------
    cls : str
        The header's ``class`` (``dictionary``, ``volVectorField``, ...).
    obj : str
        The header's ``object`` (the file's name: ``controlDict``, ``U``, ...).
    entries : Mapping
        Keyword to value, in the order written. A value is written by its type:

        - Mapping: a sub-dictionary ``key { ... }``;
        - list: a list of one item per line, ``key ( ... );``; an item is a Mapping (its
          entries, e.g. the named patches of ``boundary``), a tuple (inline, ``(0 1 2 3)``) or
          anything else as one word;
        - tuple: an inline list ``key (a b c);``, nested tuples nested;
        - bool: ``true`` / ``false``; int: as is; float: 9 significant digits (``%.9g``);
        - str: as written (so ``"uniform (0 0 0)"``, ``"[0 1 -1 0 0 0 0]"`` or a quoted
          ``'"0"'``);
        - None: the keyword alone, ``key;``.
    location : str, optional
        The header's ``location`` (``"0"``, ``"system"``, ...), written quoted.

    Returns
    -------
    str
        Keywords padded to 16 columns, four spaces per level, ``;`` after each entry.

    Examples
    --------
    >>> print(foam_file("dictionary", "demo", {"nu": 1e-5, "sub": {"on": True, "v": (1, 0.5)}}))
    FoamFile
    {
        version         2.0;
        format          ascii;
        class           dictionary;
        object          demo;
    }
    <BLANKLINE>
    nu              1e-05;
    sub
    {
        on              true;
        v               (1 0.5);
    }
    <BLANKLINE>
    """

    def word(value) -> str:
        if isinstance(value, bool):
            return "true" if value else "false"
        if isinstance(value, float):
            return f"{value:.9g}"
        if isinstance(value, tuple):
            return "(" + " ".join(word(v) for v in value) + ")"
        return str(value)

    def block(items: Mapping, level: int) -> list[str]:
        pad, lines = "    " * level, []
        for key, value in items.items():
            if isinstance(value, Mapping):
                lines += [f"{pad}{key}", f"{pad}{{", *block(value, level + 1), f"{pad}}}"]
            elif isinstance(value, list):
                lines += [f"{pad}{key}", f"{pad}("]
                for item in value:
                    if isinstance(item, Mapping):
                        lines += block(item, level + 1)
                    else:
                        lines.append(f"{pad}    {word(item)}")
                lines.append(f"{pad});")
            elif value is None:
                lines.append(f"{pad}{key};")
            else:
                lines.append(f"{pad}{key:<15} {word(value)};")
        return lines

    header = {"version": "2.0", "format": "ascii", "class": cls}
    if location is not None:
        header["location"] = f'"{location}"'
    header["object"] = obj
    top = [*block({"FoamFile": header}, 0), ""]
    for key, value in entries.items():
        top += block({key: value}, 0)
        if isinstance(value, Mapping | list):
            top.append("")
    return "\n".join(top).rstrip("\n") + "\n"
