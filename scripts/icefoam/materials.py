"""Materials and constants: cases/common/materials.in, which LIGGGHTS includes too."""
from . import case, paths


def load(overrides=()):
    """{NAME: float} of materials.in, with NAME VALUE overrides for the names it has."""
    values = case.read_variables(paths.MATERIALS)
    values.update((k, v) for k, v in dict(overrides).items() if k in values)
    return {k: float(v) for k, v in values.items()}


# the file's values, for defaults
DEFAULT = load()
