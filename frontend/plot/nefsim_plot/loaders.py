"""Reading a run folder (summary.json, probes/*.csv, tuning/*.csv) and a sweep folder
(results.csv, sweep.json, the paper's tables). Every problem is a PlotError naming the file."""

import csv
import json
import math
import os
import re
import warnings
import zlib

import numpy as np

from .errors import PlotError

RUN_FILE = "summary.json"
SWEEP_FILE = "results.csv"
SWEEP_META = "sweep.json"


def detect(folder):
    """'run' or 'sweep', or a PlotError when the folder is neither."""
    if not os.path.exists(folder):
        raise PlotError("no such folder: %s" % folder)
    if not os.path.isdir(folder):
        raise PlotError("not a folder: %s (give a run folder or a sweep folder)" % folder)
    if os.path.isfile(os.path.join(folder, RUN_FILE)):
        return "run"
    if os.path.isfile(os.path.join(folder, SWEEP_FILE)):
        return "sweep"
    raise PlotError("%s is neither a run folder (no %s) nor a sweep folder (no %s)"
                    % (folder, RUN_FILE, SWEEP_FILE))


def read_text(path):
    try:
        with open(path, "r", encoding="utf-8", newline="") as f:
            return f.read()
    except FileNotFoundError:
        raise PlotError("missing file: %s" % path) from None
    except UnicodeDecodeError as e:
        raise PlotError("%s is not UTF-8 text (byte %d)" % (path, e.start)) from None
    except OSError as e:
        raise PlotError("cannot read %s: %s" % (path, e.strerror or e)) from None


def read_json_object(path):
    text = read_text(path)
    try:
        value = json.loads(text)
    except ValueError as e:
        line = getattr(e, "lineno", None)
        where = ":%d:%d" % (line, e.colno) if line is not None else ""
        msg = getattr(e, "msg", str(e))
        raise PlotError("%s%s: not valid JSON: %s" % (path, where, msg)) from None
    if not isinstance(value, dict):
        raise PlotError("%s: expected a JSON object, got %s" % (path, type(value).__name__))
    return value


# ---------------------------------------------------------------------------------------------
# Runs

class Run:
    """A run folder: its summary and lazily read probe and tuning files."""

    def __init__(self, folder, summary):
        self.folder = folder
        self.summary = summary
        self.path = os.path.join(folder, RUN_FILE)

    # The summary's parts, checked for their type (a wrong type is a corrupt summary).
    def _part(self, key, kind, default, of_objects=False):
        """summary[key] checked to be a JSON object (kind dict) or array (list); with
        of_objects, each of its entries must be an object too."""
        value = self.summary.get(key, default)
        if value is None:
            return default
        if not isinstance(value, kind):
            raise PlotError("%s: '%s' must be a JSON %s" % (
                self.path, key, "object" if kind is dict else "array"))
        if of_objects:
            entries = value.items() if kind is dict else enumerate(value)
            for k, entry in entries:
                if not isinstance(entry, dict):
                    where = ".%s" % k if kind is dict else "[%d]" % k
                    raise PlotError("%s: %s%s must be a JSON object" % (self.path, key, where))
        return value

    @property
    def model(self):
        return str(self.summary.get("model") or os.path.basename(os.path.normpath(self.folder)))

    @property
    def model_stem(self):
        return model_stem(self.model)

    @property
    def status(self):
        return str(self.summary.get("status", "ok"))

    @property
    def dt(self):
        dt = self.summary.get("dt")
        return float(dt) if isinstance(dt, (int, float)) and dt > 0 else None

    @property
    def probes(self):
        return self._part("probes", dict, {})

    @property
    def probe_info(self):
        return self._part("probe_info", dict, {}, of_objects=True)

    @property
    def plants(self):
        return self._part("plants", dict, {})

    @property
    def ensembles(self):
        return self._part("ensembles", dict, {})

    @property
    def metric_specs(self):
        return self._part("metric_specs", list, [], of_objects=True)

    @property
    def tuning(self):
        return self._part("tuning", dict, {})

    def probe_path(self, name):
        rel = self.probes.get(name)
        if not isinstance(rel, str) or not rel:
            rel = os.path.join("probes", name + ".csv")
        return os.path.join(self.folder, rel)

    def owns(self, path):
        """False when summary.json lists the files its run wrote and `path` is not one of them
        (a file another run left in the folder), which readers then take as missing."""
        files = self.summary.get("files")
        rel = os.path.relpath(path, self.folder).replace(os.sep, "/")
        return not isinstance(files, dict) or rel in files

    def read_probe(self, name, columns=None):
        """(t, values) of a probe, or None when its file is missing.

        ``columns`` selects value columns (0-based, without t). Values is samples x columns.
        """
        path = self.probe_path(name)
        if not os.path.isfile(path) or not self.owns(path):
            return None
        size = self.probe_info.get(name, {}).get("size")
        header, data = read_series_csv(path, "t", columns, size)
        return data[:, 0], data[:, 1:]

    def probe_header(self, name):
        path = self.probe_path(name)
        if not os.path.isfile(path) or not self.owns(path):
            return None
        return read_header(path)


def load_run(folder):
    path = os.path.join(folder, RUN_FILE)
    summary = read_json_object(path)
    run = Run(folder, summary)
    # Touch every part once so a corrupt summary fails before anything is drawn.
    run.probes, run.probe_info, run.plants, run.ensembles, run.metric_specs, run.tuning
    check_files(run)
    return run


def file_crc32(path):
    crc = 0
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            crc = zlib.crc32(block, crc)
    return crc


def check_files(run):
    """Every file summary.json lists (its `files`, written last by the run) must be the one the
    run wrote: a folder whose probes come from one run and summary from another (a run killed
    while writing), or whose file was cut short, is refused rather than drawn. Folders written
    before summaries listed their files are taken as they are."""
    files = run._part("files", dict, None, of_objects=True)
    if files is None:
        return
    for rel, entry in files.items():
        path = os.path.join(run.folder, rel)
        if not os.path.isfile(path):
            raise PlotError("%s: missing, though %s lists it: the run folder is incomplete; run the model again"
                            % (path, run.path))
        size, crc = os.path.getsize(path), file_crc32(path)
        if size != entry.get("bytes") or crc != entry.get("crc32"):
            raise PlotError("%s: not the file the run of %s wrote (%d bytes, CRC-32 %d; it wrote %s bytes, CRC-32 %s): "
                            "the folder mixes two runs, or the file was cut short; run the model again"
                            % (path, run.path, size, crc, entry.get("bytes"), entry.get("crc32")))


def model_stem(path):
    """A model file's name without its folder and .yaml: a readable short label."""
    base = os.path.basename(str(path).strip().rstrip("/\\")) or str(path)
    for ext in (".yaml", ".yml"):
        if base.endswith(ext):
            base = base[: -len(ext)]
    return base


def read_header(path):
    try:
        with open(path, "r", encoding="utf-8", newline="") as f:
            line = f.readline()
    except UnicodeDecodeError:
        raise PlotError("%s is not UTF-8 text" % path) from None
    except OSError as e:
        raise PlotError("cannot read %s: %s" % (path, e.strerror or e)) from None
    fields = next(csv.reader([line]), [])
    return [x.strip() for x in fields]


def read_series_csv(path, first, columns=None, size=None):
    """A numeric CSV with a header whose first column is ``first`` ('t' or 'x').

    Returns (header, data) with data samples x (1 + selected columns); ``columns`` are 0-based
    indices of the value columns after the first one. ``size`` is the expected value count.
    """
    header = read_header(path)
    if not header or header == [""]:
        raise PlotError("%s: empty file (expected a header '%s,...')" % (path, first))
    if header[0] != first:
        raise PlotError("%s:1: the header must start with '%s', got '%s'" % (path, first, header[0]))
    if len(header) < 2:
        raise PlotError("%s:1: the header has no value columns" % path)
    if isinstance(size, int) and size > 0 and len(header) - 1 != size:
        raise PlotError("%s:1: the header has %d value columns, summary.json says %d"
                        % (path, len(header) - 1, size))
    n = len(header) - 1
    if columns is not None:
        columns = [int(c) for c in columns]
        bad = [c for c in columns if c < 0 or c >= n]
        if bad:
            raise PlotError("%s: column %d does not exist (%d value columns)" % (path, bad[0], n))
        usecols = [0] + [c + 1 for c in columns]
    else:
        usecols = None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "input contained no data": handled below
            data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2, usecols=usecols,
                              dtype=np.float64, encoding="utf-8")
    except (ValueError, IndexError) as e:
        raise PlotError("%s: not a numeric CSV: %s" % (path, _clean_numpy_message(e))) from None
    except UnicodeDecodeError:
        raise PlotError("%s is not UTF-8 text" % path) from None
    except OSError as e:
        raise PlotError("cannot read %s: %s" % (path, e.strerror or e)) from None
    width = len(usecols) if usecols is not None else n + 1
    if data.size == 0:
        data = np.zeros((0, width))
    elif data.shape[1] != width:
        raise PlotError("%s: rows have %d columns, the header has %d" % (path, data.shape[1], n + 1))
    if usecols is None:
        # loadtxt checks that rows agree with each other; check the first row against the header.
        with open(path, "r", encoding="utf-8", newline="") as f:
            f.readline()
            row = f.readline()
        if row.strip() and len(row.split(",")) != n + 1:
            raise PlotError("%s:2: %d fields, the header has %d" % (path, len(row.split(",")), n + 1))
    return header, data


def _clean_numpy_message(e):
    msg = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
    msg = msg.replace("; use `usecols` to select a subset and avoid this error", "")
    # numpy counts data rows from 1 after the skipped header: name the file's line instead.
    m = re.search(r"at row (\d+)", msg)
    if m:
        msg = msg.replace(m.group(0), "at line %d" % (int(m.group(1)) + 2))
    return msg


def read_tuning(run, ensemble):
    """(x, rates samples x neurons, neuron labels), or None when the file is missing."""
    entry = run.tuning.get(ensemble)
    rel = entry.get("file") if isinstance(entry, dict) else None
    path = os.path.join(run.folder, rel if isinstance(rel, str) and rel else
                        os.path.join("tuning", ensemble + ".csv"))
    if not os.path.isfile(path) or not run.owns(path):
        return None, path
    header, data = read_series_csv(path, "x")
    return (data[:, 0], data[:, 1:], header[1:]), path


# ---------------------------------------------------------------------------------------------
# Sweeps

class Sweep:
    """A sweep folder: results.csv as rows of strings, the axes, the metrics, the paper tables."""

    def __init__(self, folder, header, rows, meta):
        self.folder = folder
        self.header = header
        self.rows = rows  # list of dicts column -> string
        self.meta = meta
        self.path = os.path.join(folder, SWEEP_FILE)

    @property
    def spec(self):
        return self.meta.get("spec") if isinstance(self.meta.get("spec"), str) else None

    @property
    def title(self):
        return model_stem(self.spec) if self.spec else os.path.basename(os.path.normpath(self.folder))

    def column(self, name):
        return [r.get(name, "") for r in self.rows]

    def numbers(self, name):
        return np.array([to_number(v) for v in self.column(name)], dtype=float)

    def has_values(self, name):
        return name in self.header and any(v.strip() for v in self.column(name))


def load_sweep(folder):
    path = os.path.join(folder, SWEEP_FILE)
    header, rows = read_table_csv(path)
    if "status" not in header:
        raise PlotError("%s:1: no 'status' column (not a nefsim results.csv)" % path)
    meta_path = os.path.join(folder, SWEEP_META)
    meta = read_json_object(meta_path) if os.path.exists(meta_path) else {}
    for key, kind in (("axes", list), ("metrics", list), ("paper_tables", list)):
        if key in meta and meta[key] is not None and not isinstance(meta[key], kind):
            raise PlotError("%s: '%s' must be a JSON array" % (meta_path, key))
    return Sweep(folder, header, rows, meta)


def read_table_csv(path):
    """(header, rows as dicts) of a CSV table; every row must have the header's field count."""
    text = read_text(path)
    if "\0" in text:
        raise PlotError("%s: not a CSV file (it holds NUL bytes)" % path)
    try:
        records = list(csv.reader(text.splitlines()))
    except csv.Error as e:
        raise PlotError("%s: not a valid CSV file: %s" % (path, e)) from None
    if not records or not any(f.strip() for f in records[0]):
        raise PlotError("%s: empty file (expected a header row)" % path)
    header = [h.strip() for h in records[0]]
    if len(set(header)) != len(header):
        dup = next(h for h in header if header.count(h) > 1)
        raise PlotError("%s:1: column '%s' appears twice" % (path, dup))
    rows = []
    for i, rec in enumerate(records[1:], start=2):
        if not rec or (len(rec) == 1 and not rec[0].strip()):
            continue
        if len(rec) != len(header):
            raise PlotError("%s:%d: %d fields, the header has %d" % (path, i, len(rec), len(header)))
        rows.append(dict(zip(header, (v.strip() for v in rec))))
    return header, rows


_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")
_NUMBERS_IN_TEXT = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")


def to_number(text):
    """A cell as a float, NaN for an empty or non-numeric cell."""
    if text is None:
        return math.nan
    s = str(text).strip()
    if not s:
        return math.nan
    if _NUMBER.match(s) or s.lower() in ("nan", "inf", "-inf", "+inf", "infinity", "-infinity"):
        try:
            return float(s)
        except ValueError:
            return math.nan
    return math.nan


def is_number(text):
    return bool(_NUMBER.match(str(text).strip()))


def numbers_in(text):
    """Every number written in a text, e.g. '{uniform: [-0.5, 0.5]}' and '-0.5 to 0.5' both
    give (-0.5, 0.5). Used to match a categorical axis value to a paper table's key."""
    return tuple(float(x) for x in _NUMBERS_IN_TEXT.findall(str(text)))
