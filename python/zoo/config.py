"""Reading values of a zoo.Config: its resolved TOML, parsed by Python's tomllib."""

_MISSING = object()


def to_dict(config):
    """The resolved config as nested dicts."""
    import tomllib  # Python 3.11 and later (Debian 12's); imported when first needed

    return tomllib.loads(config.toml)


def get(config, key, default=_MISSING):
    """The value at the dotted KEY ("model.hidden"); ``default`` when absent,
    else zoo.Error naming the key."""
    from . import Error

    node = to_dict(config)
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            if default is not _MISSING:
                return default
            raise Error(f"zoo.Config: no key '{key}'")
        node = node[part]
    return node
