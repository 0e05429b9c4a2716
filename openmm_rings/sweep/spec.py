"""Sweep files: a base protocol and parameter axes, expanded into one run each.

A sweep file::

    name: seeds-and-systems
    base: quickstart.yaml            # a protocol file (relative to this file) or a mapping
    axes:
      system: [M0, K30, P30]         # alias of system.parameter_set
      seed: [1, 2, 3]                # alias of system.seed
      step.alpha: [0.999, 0.9995]    # any dotted path into the protocol
      rho_t: [0.13, 0.14]            # any other name fills ${rho_t} in the base protocol
    combine: product                 # or zip (all axes the same length)
    retries: 3                       # times a failed run is retried
    cluster: {kind: local, workers: 2}

Each run gets a directory named from its parameters (``system-M0_seed-1``) holding
its resolved protocol. Without a seed axis or a seed in the base protocol, each run's
seed is derived from its name (stable across invocations), so re-running the sweep
command finds the same runs.
"""

import hashlib
import itertools
import re
import string
from dataclasses import dataclass
from pathlib import Path

import yaml

from openmm_rings.errors import ParameterError
from openmm_rings.protocol.minimizer_options import validate_options
from openmm_rings.protocol.schema import resolve

ALIASES = {"system": "system.parameter_set", "seed": "system.seed"}
CLUSTER_KINDS = ("local", "slurm", "pbs")
_TOP_LEVEL = ("name", "base", "axes", "combine", "retries", "cluster")
_PATH = re.compile(r"^[a-z_]+(\.[a-z_]+|\[\d+\])+$")


@dataclass(frozen=True)
class SweepRun:
    """One point of a sweep.

    Attributes
    ----------
    name : str
        Directory name, built from the parameters.
    parameters : dict
        Axis name -> value for this run.
    protocol : dict
        The resolved protocol.
    """

    name: str
    parameters: dict
    protocol: dict


@dataclass(frozen=True)
class Sweep:
    """An expanded sweep: its name, runs, retry count and cluster section."""

    name: str
    runs: tuple
    retries: int
    cluster: dict
    axes: tuple


def is_sweep_file(path):
    """Whether the YAML file at ``path`` is a sweep (a mapping with ``axes``) rather than a
    protocol; False for a file that cannot be read or parsed (the protocol loader then
    reports it, naming the file)."""
    try:
        raw = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError):
        return False
    return isinstance(raw, dict) and "axes" in raw


def load_sweep(path):
    """Read, validate and expand a sweep file.

    Raises
    ------
    ParameterError
        Naming the offending field (``axes.seed``, ``cluster.kind``, or a protocol
        field of one expanded run, prefixed with its name).
    """
    path = Path(path)
    try:
        raw = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise ParameterError("sweep", f"no such file: {path}") from None
    except yaml.YAMLError as err:
        raise ParameterError("sweep", f"{path} is not valid YAML: {err}") from None
    if not isinstance(raw, dict):
        raise ParameterError("sweep", "must be a mapping")
    for key in raw:
        if key not in _TOP_LEVEL:
            raise ParameterError(str(key), f"unknown key; allowed: {', '.join(_TOP_LEVEL)}")
    base_text = _base_text(raw.get("base"), path.parent)
    axes = _axes(raw.get("axes"))
    combine = raw.get("combine", "product")
    if combine not in ("product", "zip"):
        raise ParameterError("combine", f"must be product or zip, got {combine!r}")
    retries = raw.get("retries", 3)
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise ParameterError("retries", f"must be an integer >= 0, got {retries!r}")
    names = [name for name, _ in axes]
    values = [vals for _, vals in axes]
    if combine == "zip":
        if len({len(v) for v in values}) > 1:
            raise ParameterError("axes", "combine: zip needs every axis to have the same length")
        points = list(zip(*values, strict=True))
    else:
        points = list(itertools.product(*values))
    runs = tuple(_expand(base_text, dict(zip(names, point, strict=True))) for point in points)
    if len({run.name for run in runs}) != len(runs):
        raise ParameterError("axes", "two runs would share a directory name (repeated values?)")
    return Sweep(
        name=str(raw.get("name", path.stem)),
        runs=runs,
        retries=retries,
        cluster=_cluster(raw.get("cluster", {})),
        axes=tuple(names),
    )


def _base_text(base, folder):
    if isinstance(base, dict):
        return yaml.safe_dump(base, sort_keys=False)
    if not isinstance(base, str):
        raise ParameterError("base", "must be a protocol file name or a protocol mapping")
    file = folder / base
    if not file.exists():
        raise ParameterError("base", f"no such protocol file: {file}")
    return file.read_text()


def _axes(raw):
    if not isinstance(raw, dict) or not raw:
        raise ParameterError("axes", "must be a mapping of axis name -> list of values")
    axes = []
    for name, values in raw.items():
        if not isinstance(values, list) or not values:
            raise ParameterError(f"axes.{name}", "must be a non-empty list of values")
        axes.append((str(name), values))
    return axes


def _cluster(raw):
    if not isinstance(raw, dict):
        raise ParameterError("cluster", "must be a mapping")
    kind = raw.get("kind", "local")
    if kind not in CLUSTER_KINDS:
        raise ParameterError(
            "cluster.kind", f"must be one of {', '.join(CLUSTER_KINDS)}, got {kind!r}"
        )
    workers = raw.get("workers", 2)
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ParameterError("cluster.workers", f"must be an integer >= 1, got {workers!r}")
    gpus = raw.get("gpus_per_worker", 0)
    if isinstance(gpus, bool) or not isinstance(gpus, int) or gpus < 0:
        raise ParameterError("cluster.gpus_per_worker", f"must be an integer >= 0, got {gpus!r}")
    return {**raw, "kind": kind, "workers": workers, "gpus_per_worker": gpus}


def run_name(parameters):
    """Directory name of a run: ``axis-value`` pairs joined by ``_``."""
    parts = []
    for name, value in parameters.items():
        label = name.replace("system.parameter_set", "system").replace("system.seed", "seed")
        text = re.sub(r"[^A-Za-z0-9.+-]", "-", str(value))
        parts.append(f"{re.sub(r'[^A-Za-z0-9_]', '-', label)}-{text}")
    return "_".join(parts)


def _expand(base_text, parameters):
    name = run_name(parameters)
    templates = {
        k: v for k, v in parameters.items() if ALIASES.get(k, k) == k and not _PATH.match(k)
    }
    try:
        text = string.Template(base_text).substitute({k: str(v) for k, v in templates.items()})
    except KeyError as err:
        raise ParameterError("base", f"placeholder ${{{err.args[0]}}} has no axis") from None
    except ValueError as err:
        raise ParameterError("base", f"bad placeholder: {err}") from None
    protocol = yaml.safe_load(text)
    for key, value in parameters.items():
        path = ALIASES.get(key, key)
        if path in templates:
            continue
        _set(protocol, path, value, f"axes.{key}")
    system = protocol.setdefault("system", {})
    if system.get("seed") is None:
        system["seed"] = int(hashlib.sha256(name.encode()).hexdigest()[:8], 16)
    try:
        resolved = resolve(protocol, minimizer_options=validate_options)
    except ParameterError as err:
        raise ParameterError(f"{name}: {err.field}", err.message) from None
    resolved["name"] = name
    return SweepRun(name=name, parameters=parameters, protocol=resolved)


def _set(protocol, path, value, field):
    keys = re.findall(r"[a-z_]+|\[\d+\]", path)
    node = protocol
    for key, following in zip(keys, keys[1:] + [None], strict=True):
        index = int(key[1:-1]) if key.startswith("[") else key
        if following is None:
            try:
                node[index] = value
            except (IndexError, TypeError):
                raise ParameterError(field, f"{path} does not exist in the base protocol") from None
            return
        try:
            node = node[index] if isinstance(index, int) else node.setdefault(index, {})
        except (IndexError, TypeError, AttributeError):
            raise ParameterError(field, f"{path} does not exist in the base protocol") from None
