"""YAML documents: safe types only, no duplicate keys, a mapping at the root, bounded input.

PyYAML keeps the last of two equal keys without a word; a typo'd copy of a key would then
change a run silently, so the loader refuses it and names the line.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from gacc_ros.errors import ConfigError
from gacc_ros.validation.files import read_text


class _StrictLoader(yaml.SafeLoader):
    """SafeLoader that refuses a key given twice in one mapping."""


def _mapping(loader: _StrictLoader, node: yaml.MappingNode, deep: bool = False):
    loader.flatten_mapping(node)
    seen = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            duplicate = key in seen
        except TypeError:  # an unhashable key (a list or mapping)
            raise yaml.constructor.ConstructorError(None, None, "a key that is a list or mapping",
                                                    key_node.start_mark) from None
        if duplicate:
            raise yaml.constructor.ConstructorError(None, None, f"duplicate key {key!r}", key_node.start_mark)
        seen.add(key)
    return loader.construct_mapping(node, deep=deep)


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping)


def parse(text: str, where: str) -> object:
    """Any YAML value of `text`; a problem is one ConfigError naming `where` and the line."""
    try:
        return yaml.load(text, Loader=_StrictLoader)  # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None)
        raise ConfigError(f"{where}: malformed YAML{f' ({problem})' if problem else ''}"
                          f"{f' at line {mark.line + 1}' if mark else ''}") from None
    except RecursionError:
        raise ConfigError(f"{where}: YAML nested too deeply") from None


def load_mapping(path, what: str = "YAML file", allow_empty: bool = True) -> dict:
    """A YAML file whose root is a mapping with string keys (empty file: {} if allow_empty)."""
    path = Path(path)
    data = parse(read_text(path, what), str(path))
    if data is None and allow_empty:
        return {}
    if not isinstance(data, dict):
        kind = "nothing" if data is None else type(data).__name__
        raise ConfigError(f"{path}: expected a mapping of names to values, got {kind}")
    bad = [k for k in data if not isinstance(k, str)]
    if bad:
        raise ConfigError(f"{path}: key {bad[0]!r} is not a name")
    return data
