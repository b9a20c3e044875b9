"""rockdem from Python: the engine and the commands of the rockdem command line.

Two ways in (docs/python.md):

* the commands, as the command line runs them, returning their results:
  ``run``, ``envelope``, ``calibrate`` (each writes its results directory,
  exactly as ``rockdem run ...`` would, and reads it back);
* a ``Simulation`` to step by hand: particle arrays as NumPy views, walls and
  particle groups to move, fix or drive, a callback every k steps.

Units are SI throughout (Pa, m, s), as in the config files.
"""

import json
import numbers
import os
import tempfile

import numpy as np

from ._rockdem import (  # noqa: F401  (the public API)
    Error,
    Simulation,
    Specimen,
    Wall,
    __build__,
    __version__,
    _analyse_curve,
    cli,
    set_threads,
    threads,
)

__all__ = [
    "Error", "Simulation", "Specimen", "Wall", "__build__", "__version__", "cli", "set_threads", "threads",
    "run", "envelope", "calibrate", "read_results", "settings", "analyse",
]

# Exit codes of the command line.
_INTERRUPTED = 3


def settings(**sections):
    """Config overrides from keywords: settings(material={"tensile_strength": 9e6})
    gives ["material.tensile_strength=9000000.0"], the form of ``set=``."""
    out = []
    for section, values in sections.items():
        for key, value in values.items():
            if isinstance(value, str):
                value = '"' + value + '"'
            elif isinstance(value, bool):
                value = "true" if value else "false"
            out.append(f"{section}.{key}={value}")
    return out


def _read_csv(path):
    """A CSV with a header line as a dict of NumPy columns (numbers as float64
    or int64, words such as a crack's type as str)."""
    with open(path) as f:
        names = f.readline().strip().split(",")
        rows = [line.rstrip("\n").split(",") for line in f if line.strip()]
    columns = {}
    for k, name in enumerate(names):
        values = [r[k] for r in rows]
        for kind in (np.int64, np.float64):
            try:
                columns[name] = np.array(values, dtype=kind)
                break
            except ValueError:
                continue
        else:
            columns[name] = np.array(values, dtype=str)
    return columns


def read_results(directory):
    """The results of one run directory: summary.json as a dict, series.csv and
    cracks.csv as dicts of NumPy columns, and the directory itself."""
    out = {"dir": directory}
    with open(os.path.join(directory, "summary.json")) as f:
        out["summary"] = json.load(f)
    for name in ("series", "cracks"):
        path = os.path.join(directory, name + ".csv")
        out[name] = _read_csv(path) if os.path.exists(path) else {}
    return out


def analyse(record, test=None, modulus_fit=None, config=None, set=None):
    """E, nu, the peak, sigma_ci and sigma_cd of a stress-strain record, read
    as ``rockdem run`` reads them: summary.json's "results" as a dict (None
    where a value is not found). No simulation: another E, nu window on a
    finished run, or the analysis of a test stepped by hand.

    record: read_results(dir) (its series, on its config.toml: the run's
    test and window) or a dict of columns named as series.csv names them:
    axial_strain, lateral_strain, axial_stress, and optionally
    lateral_stress, volumetric_strain (else eps1 + 2 eps3), tensile_cracks,
    shear_cracks, gauge_axial_strain, unbalanced_force_ratio. SI units,
    compression positive in compression tests.
    test: "tension" (no sigma_ci, sigma_cd), "ucs" or "triaxial"; default:
    the run's, or the config's test.type.
    modulus_fit: (from, to), the E, nu window as fractions of the peak;
    default: the config's [analysis] (0.1, 0.5).
    config, set: a config file and overrides to take them from instead."""
    set = _overrides(set)
    if isinstance(record, dict) and "series" in record and "dir" in record:
        if config is None:
            ran = os.path.join(record["dir"], "config.toml")
            config = ran if os.path.exists(ran) else None
        if test is None:
            test = record.get("summary", {}).get("test")
        if not record["series"]:
            raise Error(f"{record['dir']} has no series.csv to analyse")
        record = record["series"]
    if not isinstance(record, dict) or not record:
        raise TypeError("analyse() takes read_results(dir) or a dict of columns (axial_strain, "
                        f"lateral_strain, axial_stress, ...); got {record!r:.80}")
    if modulus_fit is not None:
        hint = f"modulus_fit= takes (from, to) fractions of the peak, e.g. (0.1, 0.18); got {modulus_fit!r}"
        try:
            start, end = (float(f) for f in modulus_fit)
        except (TypeError, ValueError):
            raise TypeError(hint) from None
        if not 0 < start < end <= 1:
            raise Error(hint + ": 0 < from < to <= 1")
        set += [f"analysis.modulus_fit_from={start!r}", f"analysis.modulus_fit_to={end!r}"]
    columns = {}
    for name, values in record.items():
        column = np.asarray(values)
        if column.dtype.kind not in "biuf":
            raise TypeError(f"analyse(): column {name!r} holds {column.dtype} values, not numbers")
        columns[name] = column.astype(np.float64)
    return json.loads(_analyse_curve(columns, config or "", set, test or ""))


def _call(args, out):
    code = cli(args)
    if code == _INTERRUPTED:
        raise KeyboardInterrupt(
            f"rockdem interrupted: results so far and a checkpoint are in {out}; "
            f"continue with rockdem.run(resume={out!r})")
    if code != 0:
        raise Error(f"rockdem {' '.join(args)} failed with exit code {code} (its message is above)")


def _strings(value, name, example):
    """A list of strings from a list or tuple of them; anything else (a single
    string, which would be taken letter by letter, a dict, a number) is
    refused by name before anything runs."""
    if value is None:
        return []
    if isinstance(value, (list, tuple)) and all(isinstance(v, str) for v in value):
        return list(value)
    raise TypeError(f"{name}= takes a list of strings, e.g. {example}; got {value!r}")


def _overrides(set):
    """The config overrides of set=, as the command line's --set takes them."""
    hint = ('["material.tensile_strength=9e6"] or '
            'rockdem.settings(material={"tensile_strength": 9e6})')
    if isinstance(set, dict):  # a natural guess: {"section.key": value}
        raise TypeError(f"set= takes a list of 'section.key=value' strings, e.g. {hint}; "
                        f"got the dict {set!r}")
    return _strings(set, "set", hint)


def _stresses(confining):
    """The confining stresses of envelope(), in MPa: one number or a sequence
    of them (a list, a tuple, a NumPy array), as floats written in full."""
    if isinstance(confining, numbers.Real) and not isinstance(confining, bool):
        return [float(confining)]
    if not isinstance(confining, (str, bytes, dict)):
        try:
            values = list(confining)
        except TypeError:
            values = None
        if values is not None and all(
                isinstance(c, numbers.Real) and not isinstance(c, bool) for c in values):
            return [float(c) for c in values]
    raise TypeError(f"confining= takes confining stresses in MPa, e.g. [0, 5, 10]; "
                    f"got {confining!r}")


def _common(set, threads, force, quiet):
    args = []
    for s in _overrides(set):
        args += ["--set", s]
    if threads is not None:
        args += ["--threads", str(threads)]
    if force:
        args.append("--force")
    if quiet:
        args.append("--quiet")
    return args


def run(config=None, out=None, set=None, test=None, threads=None, force=False, quiet=True,
        resume=None):
    """One lab test, as ``rockdem run CONFIG --out OUT``: writes the results
    directory and returns read_results() of it. ``test`` overrides test.type;
    ``out`` defaults to a new temporary directory."""
    if resume is not None:
        if config is not None or test is not None:
            raise Error("resume=DIR continues the run in DIR on its own config: give no config "
                        "or test beside it")
        # set= and threads= as the command line takes them beside --resume (a
        # changed value of the run's config is refused there, by name).
        _call(["run", "--resume", resume] + _common(set, threads, False, quiet), resume)
        return read_results(resume)
    if config is None:
        raise Error("give a config file to run (or resume=DIR)")
    set = _overrides(set)
    if test is not None:
        set.append(f'test.type="{test}"')
    common = _common(set, threads, force or out is None, quiet)  # the new directory is empty
    if out is None:
        out = tempfile.mkdtemp(prefix="rockdem-")
    _call(["run", config, "--out", out] + common, out)
    return read_results(out)


def _seeds(seeds):
    """The packing seeds of envelope(): one whole number >= 0 or a sequence of them."""
    if isinstance(seeds, numbers.Integral) and not isinstance(seeds, bool):
        seeds = [seeds]
    if not isinstance(seeds, (str, bytes, dict)):
        try:
            values = list(seeds)
        except TypeError:
            values = None
        if values and all(isinstance(v, numbers.Integral) and not isinstance(v, bool) and v >= 0
                          for v in values):
            return [int(v) for v in values]
    raise TypeError(f"seeds= takes packing seeds, whole numbers >= 0, e.g. [1, 2, 3]; got {seeds!r}")


def envelope(config, confining, out=None, set=None, threads=None, force=False, quiet=True,
             concurrent=None, seeds=None):
    """A failure envelope, as ``rockdem envelope CONFIG --confining ...``:
    triaxial tests at the confining stresses (in MPa, as the command line takes
    them), on the specimen of each packing seed of ``seeds`` (``--seeds``;
    None: the config's); returns the envelope's points (envelope.csv) and fits
    (fit.json, with "specimens" for several seeds)."""
    confining = _stresses(confining)
    seed_list = None if seeds is None else _seeds(seeds)
    common = _common(set, threads, force or out is None, quiet)
    if out is None:
        out = tempfile.mkdtemp(prefix="rockdem-envelope-")
    args = ["envelope", config, "--confining", ",".join(repr(c) for c in confining), "--out",
            out] + common
    if concurrent is not None:
        args += ["--concurrent", str(concurrent)]
    if seed_list is not None:
        args += ["--seeds", ",".join(str(v) for v in seed_list)]
    _call(args, out)
    result = {"dir": out, "points": _read_csv(os.path.join(out, "envelope.csv"))}
    fit = os.path.join(out, "fit.json")
    if os.path.exists(fit):
        with open(fit) as f:
            result["fit"] = json.load(f)
    return result


def calibrate(config, out=None, set=None, threads=None, extra=None):
    """A calibration, as ``rockdem calibrate CONFIG``; ``extra`` is a list of
    further command-line arguments. Returns the results directory's files."""
    common = _common(set, threads, False, False) + _strings(extra, "extra",
                                                            '["--check-spheres", "10000"]')
    if out is None:
        out = tempfile.mkdtemp(prefix="rockdem-calibrate-")
    args = ["calibrate", config, "--out", out] + common
    code = cli(args)
    if code not in (0, 4):  # 4: did not converge; the best so far is still written
        raise Error(f"rockdem calibrate failed with exit code {code} (its message is above)")
    return {"dir": out, "converged": code == 0, "files": sorted(os.listdir(out))}
