"""From a protocol file to what a run needs: the resolved protocol and its assembly.

Shared by the runner, a fork and the sweep: reading and resolving a protocol file,
building the assembly it describes, the hash that ties a checkpoint to its protocol,
and the seed a continued run must keep.
"""

import hashlib
from pathlib import Path

import yaml

from openmm_rings.assembly import Assembly
from openmm_rings.errors import ParameterError
from openmm_rings.io.layout import LOCK_FILE
from openmm_rings.population import RingPopulation
from openmm_rings.protocol.minimizer_options import validate_options
from openmm_rings.protocol.schema import resolve

_SYSTEM_FIELDS = {
    "n_rings",
    "mean_monomers",
    "mean_stiffness",
    "size_polydispersity",
    "stiffness_polydispersity",
    "system",
}


def load_protocol(path):
    """Read and resolve a protocol YAML file.

    Raises
    ------
    ParameterError
        ``protocol`` for a missing or unparsable file, else the invalid field.
    """
    try:
        raw = yaml.safe_load(Path(path).read_text())
    except FileNotFoundError:
        raise ParameterError("protocol", f"no such file: {path}") from None
    except yaml.YAMLError as err:
        raise ParameterError("protocol", f"{path} is not valid YAML: {err}") from None
    return resolve(raw, minimizer_options=validate_options)


def build_assembly(protocol):
    """The assembly a resolved protocol describes, generated at its starting density.

    Raises
    ------
    ParameterError
        With the field prefixed by its section (``system.n_rings``, ``initial.density``).
    """
    system, initial = protocol["system"], protocol["initial"]
    overrides = {k: v for k, v in system.items() if k not in ("parameter_set", "seed")}
    try:
        population = RingPopulation.named(system["parameter_set"], **overrides)
        return Assembly.generate(
            population,
            density=initial["density"],
            packing_fraction=initial["packing_fraction"],
            seed=system["seed"],
            placement=initial["placement"],
        )
    except ParameterError as err:
        section = "system" if err.field in _SYSTEM_FIELDS else "initial"
        raise ParameterError(f"{section}.{err.field}", err.message) from None


def protocol_hash(protocol):
    """SHA-256 of a resolved protocol (key order ignored), stored with checkpoints."""
    text = yaml.safe_dump(protocol, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def holds_files(directory):
    """Whether ``directory`` exists and holds anything besides its lock file."""
    directory = Path(directory)
    return directory.exists() and any(p.name != LOCK_FILE for p in directory.iterdir())


def adopt_seed(protocol, protocol_path, stored):
    """Take the stored run's seed when the protocol file leaves ``system.seed`` out.

    :func:`resolve` draws a fresh seed for a file without one; continuing a run (or
    forking one) from such a file must use the seed the stored run drew.

    Parameters
    ----------
    protocol : dict
        The resolved protocol, changed in place.
    protocol_path : str or Path
        The file it was read from.
    stored : dict
        The resolved protocol of the run directory being continued.
    """
    if protocol["system"]["seed"] != stored["system"]["seed"]:
        given = yaml.safe_load(Path(protocol_path).read_text()).get("system", {})
        if "seed" not in (given or {}):
            protocol["system"]["seed"] = stored["system"]["seed"]


def added_fields(stored, current, where, prefix=""):
    """The fields ``current`` has and ``stored`` lacks, if that is all that differs.

    A run directory keeps the protocol resolved when the run began (every default filled
    in). An option added to the code later, with the old behaviour as its default, gives
    the same file a resolution with one more field; such a run may be resumed. Any field
    whose value changed, or that the code no longer has, may not.

    Parameters
    ----------
    stored, current : dict
        Resolved protocols: the run directory's and the protocol file's now.
    where : str
        Where ``stored`` was read from (for the message).
    prefix : str
        Dotted path of the mappings compared (used in recursion).

    Returns
    -------
    list of (str, object)
        Dotted field and value of every added field.

    Raises
    ------
    ParameterError
        Naming the first field that changed or disappeared.
    """
    added = []
    for key in sorted(set(stored) | set(current), key=str):
        field = f"{prefix}{key}"
        if key not in current:
            raise ParameterError("--resume", f"the protocol stored in {where} has {field}, "
                                             "which is no longer a protocol field")
        if key not in stored:
            added.append((field, current[key]))
            continue
        old, new = stored[key], current[key]
        if isinstance(old, dict) and isinstance(new, dict):
            added += added_fields(old, new, where, f"{field}.")
        elif _same_length_mappings(old, new):
            for i, (a, b) in enumerate(zip(old, new, strict=True)):
                added += added_fields(a, b, where, f"{field}[{i}].")
        elif old != new:
            raise ParameterError("--resume", f"the protocol file differs from the protocol "
                                             f"stored in {where}: {field} is {new!r} there, "
                                             f"{old!r} in the run")
    return added


def _same_length_mappings(old, new):
    """Whether two values are lists of mappings of the same length (schedule items)."""
    return (isinstance(old, list) and isinstance(new, list) and len(old) == len(new)
            and all(isinstance(item, dict) for item in old + new))


def sets_field(path, field):
    """Whether the protocol file at ``path`` sets the dotted ``field`` itself (rather than
    leaving it to its default); ``schedule[0].to`` style indices are followed."""
    node = yaml.safe_load(Path(path).read_text())
    for part in field.split("."):
        name, _, index = part.partition("[")
        if not isinstance(node, dict) or name not in node:
            return False
        node = node[name]
        if index:
            position = int(index.rstrip("]"))
            if not isinstance(node, list) or position >= len(node):
                return False
            node = node[position]
    return True
