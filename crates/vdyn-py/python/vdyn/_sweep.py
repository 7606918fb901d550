"""The result of ``vdyn.sweep``: the summary of ``vdyn sweep``, one numpy array per column."""
import warnings

import numpy as np

from ._errors import SweepWarning


class SweepResult(dict):
    """A sweep's summary: a dict of numpy arrays by column, one row per run in run order, with
    the columns of ``vdyn sweep``'s summary CSV: ``run`` (the run index, int64), the varied
    quantities (SI, float64), ``status`` (``"ok"`` or ``"error: ..."``, str), ``final.<state>``
    (the last recorded state, in model order), ``end_time_s``, ``stop_reason`` (str),
    ``peak_lat_accel_mps2``, ``peak_yaw_rate_radps``, ``final_speed_mps``, ``distance_m``,
    ``cones_hit``, ``max_path_error_m``, ``rms_path_error_m``, ``steps``. Numbers are float64;
    a run that failed, or a value a run does not have (the path error without a driver), is NaN.

    Attributes: ``columns`` (in CSV order), ``units`` (each column's SI unit; ``""`` for the
    index, text and counts, ``None`` for a vehicle parameter varied between bare numbers),
    ``planned`` (runs of this sweep), ``total`` (runs of the whole plan), ``failed`` (runs that
    failed), ``warnings`` (the runs that finished with warnings, such as a wheel lift or a
    jack-knife: a dict of run index to the warnings in words), ``threads``."""

    __slots__ = ("columns", "units", "planned", "total", "failed", "warnings", "threads", "_csv")

    @property
    def runs(self):
        """The number of rows (runs that finished or failed)."""
        return len(dict.__getitem__(self, "run"))

    def __repr__(self):
        return (
            f"<vdyn.SweepResult runs={self.runs} columns={len(self.columns)} failed={self.failed}>"
        )

    def to_pandas(self):
        """The summary as a ``pandas.DataFrame`` in column order (needs pandas)."""
        try:
            import pandas
        except ImportError:
            raise ImportError(
                "SweepResult.to_pandas(): pandas is not installed (pip install pandas); the "
                "result's columns are numpy arrays already (result[name])"
            ) from None
        return pandas.DataFrame({c: dict.__getitem__(self, c) for c in self.columns})

    def to_csv(self, path=None):
        """``vdyn sweep``'s summary CSV (the same bytes): the text, or written to ``path``."""
        if path is None:
            return self._csv
        with open(path, "w", encoding="utf-8", newline="") as f:
            f.write(self._csv)
        return None


def _make(data, info):
    result = SweepResult()
    for c in info["columns"]:
        values = data[c]
        result[c] = values if isinstance(values, np.ndarray) else np.array(values, dtype=str)
    result.columns = list(info["columns"])
    result.units = dict(info["units"])
    result.planned = info["planned"]
    result.total = info["total"]
    result.failed = info["failed"]
    result.warnings = dict(info["warnings"])
    result.threads = info["threads"]
    result._csv = info["csv"]
    if result.failed:
        warnings.warn(
            f"vdyn.sweep: {result.failed} of {result.runs} runs failed; their rows have "
            "`error: ...` as their status",
            SweepWarning,
            stacklevel=2,
        )
    if result.warnings:
        first = min(result.warnings)
        warnings.warn(
            f"vdyn.sweep: {len(result.warnings)} of {result.runs} runs finished with warnings "
            f"(result.warnings); run {first}: {'; '.join(result.warnings[first])}",
            SweepWarning,
            stacklevel=2,
        )
    return result
